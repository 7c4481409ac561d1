# The paper's method (configs/default.yaml) in a scene it was not tuned on:
# tilted poles (capsules 0.1 to 0.3 m in radius, up to 35 degrees from
# vertical) on a ground slab (docs/scenes.md "Poles and boulders").
#   poiplan plan configs/scenes/poles.yaml --out out/poles
scene: {generator: poles, density: medium, size: [40, 40, 5], seed: 7}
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
planner: {max_loops: 8}
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
