# d_map has the wrong type on line 6.
scene: {generator: forest}
map:
  plugin: test_map
  params:
    d_map: half
searcher: {plugin: test_line}
optimizer: {plugin: test_pass}
