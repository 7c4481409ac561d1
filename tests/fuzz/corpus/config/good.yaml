# A valid configuration over the test plugins.
scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 7}
vehicle: {max_vel: 3.0, max_acc: 2.0}
map:
  plugin: test_map
  params:
    d_map: 0.5
    resolution: 0.1
searcher: {plugin: test_line, params: {d_sear: 0.2}}
optimizer: {plugin: test_pass, params: {d_opt: 1.0}}
planner: {max_loops: 4}
query: {start: [-5, 0, 1.5], goal: [5, 0, 1.5]}
