# The core's sections only (vehicle, map, searcher, optimizer, planner): what a library user
# loads without the experiments' scene, query and fly. No wall-clock budget: node, iteration
# and loop counts end the work, so the test's result does not depend on the machine.
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map: {plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}
searcher: {plugin: hybrid_astar, params: {d_sear: 0.2, time_budget_ms: 0}}
optimizer: {plugin: nlopt_lbfgs, params: {d_opt: 1.0}}
planner: {max_loops: 8, time_budget_ms: 0}
