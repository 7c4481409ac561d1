# `poiplan fly` over a point-cloud scene (voxel raycasting): the closed box of
# tests/data/enclosed_goal.pcd. A small node budget keeps the failing flights quick (a count,
# so the flight is the same on a slow machine).
scene: {file: ../data/enclosed_goal.pcd, resolution: 0.1, margin: 1.0}
vehicle: {max_vel: 2.0, max_acc: 1.0, radius: 0.15}
map: {plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}
searcher: {plugin: hybrid_astar, params: {d_sear: 0.2, max_nodes: 5000}}
optimizer: {plugin: nlopt_lbfgs, params: {d_opt: 1.0}}
planner: {max_loops: 8}
query: {start: [0, 0, 1.5], goal: [5, 0, 1.5]}
fly: {sensor: depth, camera_width: 80, camera_height: 60, time_limit: 4}
