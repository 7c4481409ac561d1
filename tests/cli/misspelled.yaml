# d_map is misspelled on line 6.
scene: {generator: forest}
map:
  plugin: test_map
  params:
    d_mapp: 0.5
searcher: {plugin: test_line}
optimizer: {plugin: test_pass}
