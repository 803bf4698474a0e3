# The default study of `make run`: both routes, both directions, 2150 kW (14 kn in calm water),
# 200 voyages per cell, on the bundled synthetic hindcast sample.
kind: study
name: default
ship: ship/general_cargo.yaml
routes_file: routes.yaml
routes:
  - {route: A, directions: [forward, reverse]}
  - {route: B, directions: [forward, reverse]}
brake_power_kw: [2150]
n_voyages: 200
window: {start: 2000-01-01T00:00:00, end: 2014-12-01T00:00:00}
seed: 20000101
thrust_models: [leishman-beddoes]
zero_thrust_variant: false
hindcast:
  files: ["../hindcast_samples/*.nc"]
