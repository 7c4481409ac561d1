# poiplan_node with a depth camera (apps/ros/poiplan.launch, docs/ros.md): the paper's method
# (heuristic map, hybrid A*, L-BFGS) with §4.2's settings. The map covers the scene section's
# box: 40 x 40 x 4 m centred on the world origin in x and y, z from 0 to 4 m (scene.size);
# nothing of the scene is inserted, the node maps from its sensor only. fly: the rules of
# `poiplan fly` (horizon, replan_interval, replan_distance, goal_tolerance), rate (the sensor's
# frame rate, for how long a stop may wait), camera_range and lidar_range (the sensors' max_range).
scene: {generator: empty, size: [40, 40, 4]}
vehicle: {max_vel: 2.0, max_acc: 1.0, radius: 0.15}
map:
  plugin: heuristic_map
  # One hit makes a voxel occupied (p_hit 0.7 > p_occupied 0.65) and one miss frees it again:
  # the node reacts to the first frame that shows a new obstacle (the flight configurations
  # keep the default 0.8, two hits, which filters single noisy returns; docs/ros.md).
  params: {resolution: 0.1, d_map: 0.5, p_occupied: 0.65}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8}
fly:
  rate: 15
  camera_range: 5
  lidar_range: 10
  horizon: 5
