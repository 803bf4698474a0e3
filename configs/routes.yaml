# Routes of the route study, Table 3 (great-circle segments; latitude N, longitude E in degrees).
# 'forward' sails from the first point to the last, as in Table 3; 'reverse' the other way.
kind: routes
routes:
  A:
    description: North of the Orkney Islands to near Reykjavik
    points:
      - [59.4841, -2.4390]
      - [63.7457, -22.8531]
    forward_name: Orkney - Iceland
    reverse_name: Iceland - Orkney
  B:
    description: Across the Bay of Biscay
    points:
      - [43.1384, -9.5786]
      - [49.1788, -5.1311]
    forward_name: Bay of Biscay, northbound
    reverse_name: Bay of Biscay, southbound
