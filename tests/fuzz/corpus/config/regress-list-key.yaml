map: {plugin: test_map, params: {[a, b]: 1}}
searcher: {plugin: test_line}
optimizer: {plugin: test_pass}
