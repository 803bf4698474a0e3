# The route study as published: both routes, both directions, four constant brake powers of the
# ship without foils (its calm-water powers at 10/12/14/16 kn), 1000 voyages per cell.
kind: study
name: paper
ship: ship/general_cargo.yaml
routes_file: routes.yaml
routes:
  - {route: A, directions: [forward, reverse]}
  - {route: B, directions: [forward, reverse]}
brake_power_kw: [686, 1225, 2150, 3724]
n_voyages: 1000
window: {start: 2000-01-01T00:00:00, end: 2014-12-01T00:00:00}
seed: 20000101
thrust_models: [leishman-beddoes]
zero_thrust_variant: true
retraction_hs_m: 6.0
abort_hs_m: 8.0
tp_range_s: [3.0, 22.0]
time_step_min: 30
hindcast:
  files: ["../hindcast_samples/*.nc"]
  source: auto
