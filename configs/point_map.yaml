# Point-map baseline (§4.1.1): one k-d tree over every occupied voxel, so the
# distance is exact everywhere; hybrid A* and L-BFGS as in the default.
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 7}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: point_map
  params: {resolution: 0.1}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8}
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
