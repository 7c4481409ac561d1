# The ROS integration test's scene (tests/ros/run.sh): an empty 12 x 8 x 4 m box to which the
# test's publisher adds a pillar 0.5 m in radius at the origin, between start and goal; the
# publisher renders depth frames of it with the flight simulator's camera. No wall-clock
# budgets: node and iteration counts end a plan, so the verdict does not depend on the machine.
scene: {generator: empty, size: [12, 8, 4]}
vehicle: {max_vel: 2.0, max_acc: 1.0, radius: 0.15}
map:
  plugin: heuristic_map
  # One hit makes a voxel occupied (p_hit 0.7 > p_occupied 0.65) and one miss frees it again:
  # the node reacts to the first frame that shows a new obstacle (the flight configurations
  # keep the default 0.8, two hits, which filters single noisy returns; docs/ros.md).
  params: {resolution: 0.1, d_map: 0.5, p_occupied: 0.65}
searcher:
  plugin: hybrid_astar
  params: {d_sear: 0.2, time_budget_ms: 0}
optimizer:
  plugin: nlopt_lbfgs
  params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}
planner: {max_loops: 8, time_budget_ms: 0}
query: {start: [-4, 0, 1.5], goal: [4, 0, 1.5]}
fly:
  sensor: depth
  rate: 15
  camera_width: 160
  camera_height: 120
  camera_range: 5
  horizon: 5
  # After the goal's plan only danger replans (no timer, no horizon end): a trajectory published
  # after the test's new obstacle appears was planned because of it.
  replan_interval: 1000
  replan_distance: 0
