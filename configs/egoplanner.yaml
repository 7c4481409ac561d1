# EgoPlanner-style baseline (Zhou et al. 2021): a grid A* initial path and
# {p, v} pairs from A* detours around colliding stretches instead of a
# distance field. The map is only used for occupancy (and d_sear in the search).
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 7}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: astar
  params: {d_sear: 0.2}
optimizer:
  plugin: ego_rebound
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8}
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
