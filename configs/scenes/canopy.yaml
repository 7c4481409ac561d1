# The paper's method (configs/default.yaml) under a canopy: trunks carrying two to four
# nearly level branches 1.5 to 4 m long that leave them between 0.8 and 3 m, across the
# heights the vehicle flies, on a ground slab (docs/scenes.md "Halls and canopies").
#   poiplan plan configs/scenes/canopy.yaml --out out/canopy
scene: {generator: canopy, density: medium, size: [40, 40, 5], seed: 7}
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
planner: {max_loops: 8, poi_radius: d_opt}
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
