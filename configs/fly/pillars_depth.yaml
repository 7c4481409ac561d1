# The paper's first onboard setup (§4.2, F450 with a RealSense D455): nine
# pillars 0.2 m in diameter in a 12 m x 12 m x 6 m map, a depth camera, the
# heuristic map (d_map 0.5 m), hybrid A* (d_sear 0.2 m) and L-BFGS (d_opt 1 m),
# a 5 m planning horizon, 2 m/s and 1 m/s^2.
#   poiplan fly configs/fly/pillars_depth.yaml --out out/fly/pillars
scene: {generator: pillars, size: [12, 12, 6], seed: 1}
vehicle: {max_vel: 2.0, max_acc: 1.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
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
query: {start: [-5, -5, 1.5], goal: [5, 5, 1.5]}
fly:
  tracking: quadrotor  # a vehicle that tracks as a real one does (docs/flight.md)
  sensor: depth
  rate: 15
  camera_fov_horizontal: 87
  camera_fov_vertical: 58
  camera_width: 160
  camera_height: 120
  camera_range: 5
  noise_quadratic: 0.005    # stereo depth noise, about 2 % at 4 m (D455)
  horizon: 5
  time_limit: 60
