# Published results of the route study this project implements, typed in from its text for the
# validation report (docs/make_report.py -> docs/validation.md). Nothing here is read by the
# package at run time.
#
# Source: Boeckmann, E., Steen, S. & Myrhaug, D., "Fuel savings for a general cargo ship employing
# retractable bow foils" (the route study; ../shared/seeds/001_ab7b6f2ac3b82ea2.txt), section 4.1
# (calm-water powers), section 5 (Tables 4-8) and the text of sections 4.3-5 (qualitative
# findings about Figs. 7-21, whose curves are not in the extracted text).
#
# Rows of Tables 4-8 are keyed by (route, direction) of configs/routes.yaml:
#   A forward = "Orkney - Iceland", A reverse = "Iceland - Orkney",
#   B forward = "Across the Bay of Biscay, northbound", B reverse = "... southbound".
# Columns are the constant brake powers of the ship without foils [kW].
source: >-
  Boeckmann, Steen & Myrhaug, Fuel savings for a general cargo ship employing retractable bow
  foils (route study), sections 4-5, Tables 4-8
brake_power_kw: [686, 1225, 2150, 3724]
calm_water:
  # Section 5: "The constant brake powers of 686, 1225, 2150, and 3724 kW correspond to
  # calm-water speeds of 10, 12, 14, and 16 knots" (Hollenbach 1998, eta_D 0.6, eta_S 0.97).
  speed_kn: [10, 12, 14, 16]
  brake_power_kw: [686, 1225, 2150, 3724]
n_voyages: 1000
routes:
  - {route: A, direction: forward, name: Orkney - Iceland}
  - {route: A, direction: reverse, name: Iceland - Orkney}
  - {route: B, direction: forward, name: "Across the Bay of Biscay, northbound"}
  - {route: B, direction: reverse, name: "Across the Bay of Biscay, southbound"}
tables:
  table4:
    title: Mean fuel savings in percent (model 2, Leishman-Beddoes)
    unit: "%"
    values:
      A forward: [38, 29, 22, 16]
      A reverse: [41, 31, 21, 16]
      B forward: [34, 25, 17, 12]
      B reverse: [31, 23, 17, 11]
  table5:
    title: Mean fuel savings in percent when the foil thrust is set to zero
    unit: "%"
    values:
      A forward: [5, 5, 5, 6]
      A reverse: [4, 4, 4, 4]
      B forward: [3, 4, 4, 4]
      B reverse: [4, 4, 4, 4]
  table6:
    title: Number of simulated voyages aborted to complete 1000 voyages (Hs 0-8 m, Tp 3-22 s)
    unit: voyages
    values:
      A forward: [38, 34, 35, 29]
      A reverse: [33, 28, 26, 19]
      B forward: [11, 8, 6, 6]
      B reverse: [15, 8, 5, 11]
  table7:
    title: Percentage of sailing time where the foils are retracted
    unit: "%"
    values:
      A forward: [5, 6, 8, 9]
      A reverse: [5, 6, 9, 10]
      B forward: [2, 4, 7, 9]
      B reverse: [3, 5, 8, 13]
  table8:
    title: Percentage of sailing time where at least one part of one foil comes out of water
    unit: "%"
    values:
      A forward: [0.18, 0.16, 0.15, 0.12]
      A reverse: [0.27, 0.27, 0.21, 0.23]
      B forward: [0.13, 0.13, 0.12, 0.13]
      B reverse: [0.09, 0.08, 0.08, 0.06]
# Headline of the abstract: Orkney - Iceland at 2150 kW (14 kn calm water), 22 % mean saving.
headline: {route: A, direction: forward, brake_power_kw: 2150, mean_saving_pct: 22}
# What the text says about the figures (their curves are not in the extracted text).
figures:
  fig7: >-
    Heave and pitch RAOs in head seas at 0, 9 and 18 kn: no foil effect at 0 kn (linear theory,
    zero speed gives zero foil lift); the motion damping of the foils is significant when the
    speed increases.
  fig8: >-
    Added resistance in waves, head seas, Hs 2.5-4.5 m: (a) against Tp at 12 kn, highest at
    Tp = 9.1 s; (b) against speed at Tp 9.1 s. The foils clearly reduce the added resistance,
    particularly at the highest speeds.
  fig10_13: >-
    Innermost port section, Hs 4.5 m, Tp 9.1 s, head seas. 0 kn: L-B gives questionably high
    thrust, quasi-static near zero. 3 kn: L-B still large thrust, quasi-static negative mean
    thrust (static CC < 0 for 29-49 deg occurs often). 6 and 9 kn: both positive. Quasi-static
    stalls abruptly above about 20 deg while L-B maintains the chordwise force; below static
    stall the quasi-static model gives the higher chordwise force.
  fig14_16: >-
    Foil thrust and required brake power against speed (3 kn steps, spline fits), Hs 2.5/3.5/4.5
    m, Tp 9.1 s, head seas: oscillatory thrust curves; model differences shrink with lower Hs
    and higher speed; model 2 gives less thrust than the two-way coupled model 3.
  fig17_20: >-
    Fuel-saving histograms per route direction and brake power (1000 voyages): savings near
    100 % on some voyages at low power, near 0 % on others.
  fig21: >-
    Orkney - Iceland, 2150 kW: going from 100 to 1000 voyages changes the mean saving minimally;
    100 voyages are enough for a reasonably converged mean.
# Not from the route study: a real wave-direction climate near route B's start, to measure the
# direction mix of our synthetic hindcast sample against. Source: ERA5 hourly point series of
# about 85 years (1940-2024), probable location 41.148 N 9.582 W off Leixoes/Porto, about 220 km
# south of route B's start; joint Hs-mwd table (section E) of ricbencar/wave-wind-statistics
# (MIT), as described in ../shared/reference/metocean/CLIMATE.md section 2a. Percent of time per
# 30-degree bin of mean wave direction (coming from, degrees true), summed over all Hs rows, and
# over the rows with Hs >= 2.566 m.
reference_climate:
  source: >-
    ERA5 hourly point series, probable location 41.148 N 9.582 W (ricbencar/wave-wind-statistics,
    report section E: joint distribution of swh and mwd), via CLIMATE.md section 2a
  lat: 41.148
  lon: -9.582
  mwd_bin_low_deg: [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]
  mwd_pct_all: [1.75, 0.14, 0.06, 0.05, 0.09, 0.28, 0.97, 2.68, 7.21, 24.07, 37.26, 25.44]
  mwd_pct_hs_above_2_6: [1.72, 0.01, 0.01, 0.02, 0.04, 0.42, 1.54, 4.17, 10.28, 28.13, 34.65, 18.99]
