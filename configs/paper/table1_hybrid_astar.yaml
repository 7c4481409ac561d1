# Paper §4.1.2, Table 1 and Fig. 6: the searcher hybrid_astar with the heuristic map
# (d_map 0.5 m) in the medium forest; d_sear 0.2 m, d_opt 1.0 m, 3 m/s, 2 m/s^2.
# Searcher budget 1 s (default 100 ms for hybrid A*): on a shared machine the default ran
# out in ESDF and point-map runs; search times are reported as measured.
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 201}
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
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
