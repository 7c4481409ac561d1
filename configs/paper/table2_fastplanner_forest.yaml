# Paper §4.1.4, Table 2 (and Fig. 9 with a d_opt sweep): FastPlanner-style: ESDF truncated at d_map + hybrid A* + L-BFGS
# in the forest scene; d_map 0.5 m, d_opt 1.5 m, lambda_s/f/o 2.0/0.01/1.0;
# random start/goal pairs 12 m apart (the paper's paths are 11 to 15 m long).
# Searcher budget 1 s (default 100 ms for hybrid A*): on a shared machine the default ran
# out in ESDF and point-map runs; search times are reported as measured.
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 401}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: esdf_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, time_budget_ms: 1000, poi_source: search}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.5, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8, poi_radius: band, poi_tolerance: 0}   # the paper's POI and loop rules
query: {random_pairs: 30, distance: 12.0, seed: 41}
