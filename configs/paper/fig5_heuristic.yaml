# Paper §4.1.1, Fig. 5: heuristic map (d_map = d_opt / 2) in a 40 x 40 x 5 m
# forest; hybrid A* and L-BFGS as in the paper. scripts/reproduce-paper.sh sweeps
# d_opt (0.5 .. 2.0 m, with the map's d_map tied to it) and the density.
# Searcher budget 1 s (default 100 ms for hybrid A*): on a shared machine the default ran
# out in ESDF and point-map runs; search times are reported as measured.
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 101}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}   # d_map = d_opt / 2
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, time_budget_ms: 1000, poi_source: search}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8, poi_radius: band, poi_tolerance: 0}   # the paper's POI and loop rules
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
