# The paper's map and optimizer (configs/default.yaml) in 3-D structure they were not tuned on:
# a hall of walls from a floor to a ceiling, each with three to five windows of 1.0 to 1.6 m
# between 0.9 and 3.1 m up; the windows are the only way on (docs/scenes.md "Halls and
# canopies"). The searcher is OMPL's RRT-Connect: hybrid A*'s heuristic ignores the walls, so
# on this 36 m query through five walls it floods their faces and exceeds its 100 ms budget
# (issue 24; docs/searchers.md "3-D structure"). Try it with --set searcher.plugin=hybrid_astar
# --set searcher.params={d_sear: 0.2} and shorter queries.
#   poiplan plan configs/scenes/hall.yaml --out out/hall
scene: {generator: hall, density: medium, size: [40, 40, 5], seed: 7}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: ompl
  params: {d_sear: 0.2, planner: RRTConnect}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8, poi_radius: d_opt}
query: {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
