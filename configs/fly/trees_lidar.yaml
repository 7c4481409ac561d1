# The paper's second onboard setup (§4.2, SU17 with a Livox MID-360): randomly
# placed trees in a 12 m x 12 m x 6 m map, a 360-degree LiDAR, the heuristic map
# (d_map 0.5 m), hybrid A* (d_sear 0.2 m) and L-BFGS (d_opt 1 m), a 5 m planning
# horizon, 2 m/s and 1 m/s^2.
#   poiplan fly configs/fly/trees_lidar.yaml --out out/fly/trees
scene: {generator: trees, density: medium, size: [12, 12, 6], seed: 1}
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
  sensor: lidar
  rate: 10
  lidar_fov_horizontal: 360
  lidar_elevation_min: -7
  lidar_elevation_max: 52
  lidar_rays_horizontal: 360
  lidar_rays_vertical: 32
  lidar_range: 10
  noise_stddev: 0.02        # MID-360 range precision
  horizon: 5
  time_limit: 60
