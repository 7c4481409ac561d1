# A 40 m flight across the paper's medium-density forest (§4.1: 80 cylinders and
# 60 rings in 40 m x 40 m x 5 m), diagonally from corner to corner, with the
# depth camera and the onboard settings of §4.2 (5 m horizon, 2 m/s, 1 m/s^2).
#   poiplan fly configs/fly/forest_40m.yaml --out out/fly/forest
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 7}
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
query: {start: [-14.14, -14.14, 1.5], goal: [14.14, 14.14, 1.5]}
fly:
  tracking: quadrotor  # a vehicle that tracks as a real one does (docs/flight.md)
  sensor: depth
  rate: 15
  camera_width: 160
  camera_height: 120
  camera_range: 5
  noise_quadratic: 0.005
  horizon: 5
  time_limit: 120
