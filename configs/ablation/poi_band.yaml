# POI-rule ablation (issue 12, docs/results.md "POIs beyond the band"): the paper's rule.
# The Table 2 setting: d_map 0.5, d_opt 1.5, lambda_s / lambda_f / lambda_o = 2.0 / 0.01 / 1.0.
# The scene and the queries are set on the command line by scripts/poi-ablation.sh.
scene: {density: medium, size: [40, 40, 5], seed: 401}   # the forest unless the script says otherwise
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, poi_source: search}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.5, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8, poi_radius: band, poi_tolerance: 0}   # the paper's POI and loop rules
query: {random_pairs: 20, distance: 15.0, seed: 41}
