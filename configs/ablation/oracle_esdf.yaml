# POI-rule ablation (issue 12): the full-information oracle, an ESDF whose band reaches d_opt
# (d_map = d_opt = 1.5), with the same searcher, optimizer and weights as poi_band.yaml.
scene: {density: medium, size: [40, 40, 5], seed: 401}   # the forest unless the script says otherwise
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: esdf_map
  params: {resolution: 0.1, d_map: 1.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, poi_source: search}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.5, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8}
query: {random_pairs: 20, distance: 15.0, seed: 41}
