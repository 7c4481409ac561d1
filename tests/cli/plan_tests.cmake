# `poiplan plan` end to end through the bundled plugins: outputs and exit statuses.
set(PLAN_SCENE ${CMAKE_CURRENT_SOURCE_DIR}/data/enclosed_goal.pcd)
set(PLAN_OUT ${CMAKE_CURRENT_BINARY_DIR}/plan_out)
poiplan_cli_test(plan_writes_all_outputs 0 "planned heuristic_map \\+ hybrid_astar \\+ nlopt_lbfgs"
  bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_outputs.sh ${POIPLAN_EXE} ${PROJECT_SOURCE_DIR}/configs/default.yaml
  ${PLAN_OUT}/ok --set scene.size=[12,12,4] --set query.start=[-5,0,1.5] --set query.goal=[5,0,1.5]
  ${UNTIMED})
poiplan_cli_test(plan_unreachable_goal_exits_1 1 "no trajectory: search failed"
  ${POIPLAN_EXE} plan ${PROJECT_SOURCE_DIR}/configs/default.yaml --scene ${PLAN_SCENE}
  --start 0,0,1.5 --goal 5,0,1.5 ${UNTIMED} --set searcher.params.max_nodes=5000
  --out ${PLAN_OUT}/unreachable)
poiplan_cli_test(plan_start_in_obstacle_exits_2 2 "--start = \\[5.5, 0, 1.5\\] is inside or touching an obstacle"
  ${POIPLAN_EXE} plan ${PROJECT_SOURCE_DIR}/configs/default.yaml --scene ${PLAN_SCENE}
  --start 5.5,0,1.5 --goal 0,0,1.5 --out ${PLAN_OUT}/inside)
poiplan_cli_test(plan_bad_start_exits_2 2 "--start '1,2': expected three finite numbers"
  ${POIPLAN_EXE} plan ${PROJECT_SOURCE_DIR}/configs/default.yaml --start 1,2 --out ${PLAN_OUT}/bad)
poiplan_cli_test(plan_goal_outside_map_exits_2 2 "--goal = \\[50, 0, 1.5\\] is outside the map"
  ${POIPLAN_EXE} plan ${PROJECT_SOURCE_DIR}/configs/default.yaml --scene ${PLAN_SCENE}
  --start 0,0,1.5 --goal 50,0,1.5 --out ${PLAN_OUT}/outside)
# A rolling map holds a window centred on the scene: a start outside it says so and how to fix it.
poiplan_cli_test(plan_outside_rolling_window_exits_2 2 "query.start = \\[-18, 0, 1.5\\] is outside the map's window, which spans \\[-8, -8, 0\\] to \\[8, 8, 5\\] of the scene's \\[-20, -20, 0\\] to \\[20, 20, 5\\]: a rolling map .* set map.params.rolling: false"
  ${POIPLAN_EXE} plan ${PROJECT_SOURCE_DIR}/configs/default.yaml --set map.params.rolling=true
  --set map.params.window_xy=16 --out ${PLAN_OUT}/rolling)
poiplan_cli_test(plan_missing_scene_file_exits_2 2 "no_such.pcd"
  ${POIPLAN_EXE} plan ${PROJECT_SOURCE_DIR}/configs/default.yaml --scene no_such.pcd --out ${PLAN_OUT}/missing)
