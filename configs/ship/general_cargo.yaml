# Case vessel of the route study (Boeckmann, Steen & Myrhaug, "Fuel savings for a general cargo
# ship employing retractable bow foils"): Table 1 (main particulars) and Table 2 (wavefoils).
kind: ship
name: general_cargo
description: 100 m general cargo vessel with two retractable bow foils
source: Route study, Tables 1-2 and section 4.1
service_speed_kn: 14
hull:
  lpp_m: 99.90
  lwl_m: 106.61
  loa_m: 110.39
  beam_m: 19.39
  draught_m: 6.00
  displacement_m3: 7706.41
  wetted_surface_m2: 2588.62
  waterplane_area_m2: 1687.55
  cb: 0.612
  cp: 0.616
  cm: 0.993
  cwp: 0.816
  pitch_gyradius_frac_lpp: 0.25
  screws: single
above_water:
  front_area_m2: 400
  side_area_m2: 1161
# Calm water: Hollenbach (1998), single screw, minimum curve, correlation allowance, CB from the
# displacement on Lpp (0.663; the stated 0.612 refers to a longer length). Gives 688/1232/2178/
# 3810 kW at 10/12/14/16 kn against the paper's 686/1225/2150/3724 kW. See docs/calm_water.md.
resistance:
  method: hollenbach
  hollenbach_curve: minimum
  hollenbach_screws: single
  hollenbach_cb: volume_lpp
  correlation_allowance: true
  clip_ratios: false
propulsion:
  eta_d: 0.6
  eta_s: 0.97
  mcr_kw: 3900
wind:
  cx_curve: blendermann1994_offshore_supply_vessel
foils:
  section: naca0015
  span_m: 8.50
  root_chord_m: 3.20
  tip_chord_m: 2.00
  span_slope_deg: 6.0
  pitch_deg: 0.0
  x_quarter_chord_from_ap_m: 94.448
  # Not given in the route study: root 1.5 m above the keel, at the hull side (docs/seakeeping.md)
  root_depth_m: 4.5
  count: 2
  n_sections: 4
  # Finite-span correction: the hull side is taken as a reflection plane at the root, so
  # A = 2 b^2 / S = 6.54 (3.27 with a free root); see docs/foil_model.md for the choice.
  effective_aspect_ratio: 6.54
