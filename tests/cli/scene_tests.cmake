# `poiplan scene` command-line contract (issue #3); included at the end of
# tests/CMakeLists.txt, which defines poiplan_cli_test, POIPLAN_EXE, TP and CLI_DATA.
set(SCENE_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(SCENE_OUT ${CMAKE_CURRENT_BINARY_DIR}/scene_cli)
file(MAKE_DIRECTORY ${SCENE_OUT})
poiplan_cli_test(scene_writes_pcd_and_png 0
                 "wrote [0-9]+ points to .*forest.pcd and a top view to .*forest.png: forest \\(high\\): 8 cylinders, 6 rings"
                 ${POIPLAN_EXE} ${TP} scene ${CLI_DATA}/good.yaml --out ${SCENE_OUT}/forest.pcd
                 --png ${SCENE_OUT}/forest.png --set scene.size=[10,10,3] --set scene.density=high)
poiplan_cli_test(scene_truncated_file 2 "scene_truncated.pcd': truncated: the header announces 10 points"
                 ${POIPLAN_EXE} ${TP} scene ${SCENE_DATA}/scene_from_file.yaml --out ${SCENE_OUT}/t.pcd)
poiplan_cli_test(scene_missing_x_field 2 "scene_missing_x.pcd': has no field 'x'"
                 ${POIPLAN_EXE} ${TP} scene ${SCENE_DATA}/scene_from_file.yaml --out ${SCENE_OUT}/x.pcd
                 --set scene.file=${SCENE_DATA}/scene_missing_x.pcd)
poiplan_cli_test(scene_unwritable_output 2 "cannot write '.*no_such_folder/s.pcd'.*does not exist"
                 ${POIPLAN_EXE} ${TP} scene ${CLI_DATA}/good.yaml --out ${SCENE_OUT}/no_such_folder/s.pcd
                 --set scene.size=[4,4,2])
poiplan_cli_test(scene_needs_out 2 "" ${POIPLAN_EXE} ${TP} scene ${CLI_DATA}/good.yaml)
poiplan_cli_test(scene_empty_file 2 "scene_empty.pcd': the file is empty"
                 ${POIPLAN_EXE} ${TP} scene ${SCENE_DATA}/scene_from_file.yaml --out ${SCENE_OUT}/e.pcd
                 --set scene.file=${SCENE_DATA}/scene_empty.pcd)
poiplan_cli_test(scene_unknown_data 2 "scene_unknown_data.pcd': unknown DATA 'binary_zstd'"
                 ${POIPLAN_EXE} ${TP} scene ${SCENE_DATA}/scene_from_file.yaml --out ${SCENE_OUT}/u.pcd
                 --set scene.file=${SCENE_DATA}/scene_unknown_data.pcd)
poiplan_cli_test(scene_wrong_points 2 "scene_wrong_points.pcd': POINTS 4 disagrees with WIDTH 3"
                 ${POIPLAN_EXE} ${TP} scene ${SCENE_DATA}/scene_from_file.yaml --out ${SCENE_OUT}/w.pcd
                 --set scene.file=${SCENE_DATA}/scene_wrong_points.pcd)
