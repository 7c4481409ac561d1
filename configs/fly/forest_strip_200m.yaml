# A 200 m flight along a strip of the paper's medium-density forest (210 m x 20 m x 5 m:
# 210 cylinders and 158 rings at the density of §4.1), with a rolling map: the heuristic
# map keeps a 16 m x 16 m window of voxels centred on the vehicle (5 m camera + 2 m before
# it re-centres, with a metre to spare), so that its memory is the window's whatever the
# flight's length (docs/flight.md "Long flights").
#   poiplan fly configs/fly/forest_strip_200m.yaml --out out/fly/strip
# CI flies its short form (60 m of the same strip):
#   poiplan fly configs/fly/forest_strip_200m.yaml --set query.start=[-30,0,1.5] \
#     --set query.goal=[30,0,1.5]
scene: {generator: forest, density: medium, size: [210, 20, 5], seed: 11}
vehicle: {max_vel: 2.0, max_acc: 1.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5, rolling: true, window_xy: 16, window_recentre: 2}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
# Stay near the flight height, where the sensor looks, and never below 0.5 m: the generated
# scenes have no ground, and below the camera's view is space no frame has shown (issue 22;
# docs/flight.md "Altitude").
planner: {max_loops: 8, preferred_z: 1.5, z_min: 0.5}
query: {start: [-100, 0, 1.5], goal: [100, 0, 1.5]}
fly:
  tracking: quadrotor  # a vehicle that tracks as a real one does (docs/flight.md)
  sensor: depth
  rate: 15
  camera_width: 160
  camera_height: 120
  camera_range: 5
  noise_quadratic: 0.005
  horizon: 5
  time_limit: 300
