# A file scene for the `poiplan scene` command-line tests; the path is relative to this file.
scene: {file: scene_truncated.pcd}
map: {plugin: test_map}
searcher: {plugin: test_line}
optimizer: {plugin: test_pass}
