# The paper's method (Li et al., Drones 2026): heuristic map (long-term band of
# d_map = 0.5 m plus short-term POIs) + improved hybrid A* + L-BFGS, with the
# parameters of §4.1.3, over a generated medium-density forest.
#   poiplan plan configs/default.yaml --out out/default
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 7}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
# POIs out to d_opt (beyond the paper, docs/results.md); poi_radius: band is the paper's rule.
planner: {max_loops: 8, poi_radius: d_opt}
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
