# Paper §4.1.3, Fig. 7: completeness in the high-density forest, 80 x 80 x 5 m,
# random start/goal pairs 10 m apart; heuristic map d_map 0.5, hybrid A* d_sear 0.2,
# d_opt 1.0, lambda_s/f/o 2.0/0.01/1.0, 3 m/s, 2 m/s^2. Run with --vary query: one scene,
# a new query per trial (the paper's Fig. 7a shows 1000 trials in one scene).
# Searcher budget 1 s (default 100 ms for hybrid A*): on a shared machine the default ran
# out in ESDF and point-map runs; search times are reported as measured.
scene: {generator: forest, density: high, size: [80, 80, 5], seed: 301}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, time_budget_ms: 1000, poi_source: search}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8, poi_radius: band, poi_tolerance: 0}   # the paper's POI and loop rules
query: {random_pairs: 1000, distance: 10.0, seed: 1}
