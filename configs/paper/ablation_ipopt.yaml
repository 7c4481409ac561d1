# Optimizer ablation (beyond the paper): ipopt on the same queries as its pair, medium
# forest, heuristic map + hybrid A*, d_opt 1.0. Ipopt keeps the velocity and acceleration
# limits as constraints, so its feasibility penalty lambda_f is 0 (configs/ipopt.yaml).
# Searcher budget 1 s (default 100 ms for hybrid A*): on a shared machine the default ran
# out in ESDF and point-map runs; search times are reported as measured.
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 501}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, time_budget_ms: 1000, poi_source: search}
optimizer:
  plugin: ipopt
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.0}
planner: {max_loops: 8, poi_radius: band, poi_tolerance: 0}   # the paper's POI and loop rules
query: {random_pairs: 30, distance: 10.0, seed: 51}
