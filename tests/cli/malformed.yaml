map:
  plugin: test_map
  params: {d_map: 0.5
searcher: [test_line
