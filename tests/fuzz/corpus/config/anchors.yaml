base: &b {plugin: test_map, params: {d_map: 0.5}}
map: *b
searcher: {plugin: test_line}
optimizer: {plugin: test_pass}
