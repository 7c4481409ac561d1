# Issue 22's forest target for the ROS test (tests/ros/run.sh with POIPLAN_ROS_FOREST_LEGS, or
# ros_test_driver --forest-legs N): the paper's medium-density forest (per 40 m x 40 m: 80
# cylinders and 60 rings; here 30 m x 30 m x 4 m) flown leg after leg by the driver's quadrotor
# with the onboard settings of configs/fly/forest_40m.yaml, and the normal replanning rules
# (timer and horizon-end replans on, unlike ros_test.yaml). No wall-clock budgets: node,
# iteration and loop counts end each plan, so what is planned does not depend on the machine's
# speed. The driver picks its own legs (through the trees, from query.start); query.goal only
# keeps a second corner clear of trees.
scene: {generator: forest, density: medium, size: [30, 30, 4], seed: 7}
vehicle: {max_vel: 2.0, max_acc: 1.0, radius: 0.15}
map:
  plugin: heuristic_map
  params: {resolution: 0.1, d_map: 0.5}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, time_budget_ms: 0}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
# Stay near the flight height, where the camera looks, and above 0.5 m (docs/flight.md "Altitude").
planner: {max_loops: 8, time_budget_ms: 0, preferred_z: 1.5, z_min: 0.5}
query: {start: [-11, -11, 1.5], goal: [11, 11, 1.5], seed: 1}
fly:
  tracking: quadrotor  # the node does not simulate; the driver flies its QuadrotorModel
  sensor: depth
  rate: 15
  camera_width: 160
  camera_height: 120
  camera_range: 5
  noise_quadratic: 0.005
  horizon: 5
