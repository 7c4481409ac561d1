# `poiplan fly` end to end through the bundled plugins: outputs and exit statuses.
# The flight tests in sim_tests (test_flight.cpp, test_sensors.cpp) and the job tests in
# experiments_tests load the bundled plugins from the build tree too.
if(POIPLAN_BUNDLED_PLUGINS)
  add_dependencies(sim_tests ${POIPLAN_BUNDLED_PLUGINS})
  add_dependencies(experiments_tests ${POIPLAN_BUNDLED_PLUGINS})
endif()
set(FLY_OUT ${CMAKE_CURRENT_BINARY_DIR}/fly_out)
set(FLY_CONFIG ${PROJECT_SOURCE_DIR}/configs/fly/pillars_depth.yaml)
poiplan_cli_test(fly_writes_all_outputs 0 "flight outputs OK"
  bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fly_outputs.sh ${POIPLAN_EXE} ${FLY_CONFIG} ${FLY_OUT}/ok
  --set fly.camera_width=80 --set fly.camera_height=60 ${UNTIMED})
poiplan_cli_test(fly_lidar_reaches_goal 0 "reached the goal"
  ${POIPLAN_EXE} fly ${PROJECT_SOURCE_DIR}/configs/fly/trees_lidar.yaml --out ${FLY_OUT}/lidar
  --set fly.lidar_rays_horizontal=180 --set fly.lidar_rays_vertical=16 ${UNTIMED})
# The long flight in its short form: 60 m of the 200 m strip with the rolling map (issue 14).
poiplan_cli_test(fly_rolling_strip_short 0 "rolling flight OK"
  bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fly_rolling.sh ${POIPLAN_EXE}
  ${PROJECT_SOURCE_DIR}/configs/fly/forest_strip_200m.yaml ${FLY_OUT}/strip ${UNTIMED})
# A goal inside a closed box (a point-cloud scene: voxel raycasting): never reached.
poiplan_cli_test(fly_unreachable_goal_exits_1 1 "flight failed: time limit of 4 s reached"
  ${POIPLAN_EXE} fly ${CLI_DATA}/fly_file.yaml --out ${FLY_OUT}/unreachable ${UNTIMED})
# The same goal with a long time limit: the flight notices it makes no progress and ends as
# stalled (exit 1) instead of hovering until the limit (issue 17, fault 3).
poiplan_cli_test(fly_no_progress_stalls_exits_1 1 "flight failed: stalled: in 3 s the vehicle came less than 0.5 m nearer the goal"
  ${POIPLAN_EXE} fly ${CLI_DATA}/fly_file.yaml --out ${FLY_OUT}/stalled --set fly.time_limit=600
  --set fly.stall_time=3 ${UNTIMED})
add_test(NAME cli.fly_stalled_summary
         COMMAND bash -c "grep -q '\"status\": \"stalled\"' ${FLY_OUT}/stalled/summary.json && echo PASS")
set_tests_properties(cli.fly_stalled_summary PROPERTIES DEPENDS cli.fly_no_progress_stalls_exits_1
                     PASS_REGULAR_EXPRESSION "PASS")
poiplan_cli_test(fly_start_in_obstacle_exits_2 2 "query.start = \\[5.5, 0, 1.5\\] is inside or touching an obstacle"
  ${POIPLAN_EXE} fly ${CLI_DATA}/fly_file.yaml --set query.start=[5.5,0,1.5] --set query.goal=[0,0,1.5]
  --out ${FLY_OUT}/inside)
poiplan_cli_test(fly_goal_outside_map_exits_2 2 "query.goal = \\[50, 5, 1.5\\] is outside the map"
  ${POIPLAN_EXE} fly ${FLY_CONFIG} --set query.goal=[50,5,1.5] --out ${FLY_OUT}/outside)
poiplan_cli_test(fly_misspelled_key_exits_2 2 "fly.horizn: unknown key for section 'fly'; did you mean 'horizon'"
  ${POIPLAN_EXE} fly ${FLY_CONFIG} --set fly.horizn=3 --out ${FLY_OUT}/bad)
poiplan_cli_test(fly_step_longer_than_frame_exits_2 2 "fly.step = 0.5 s is longer than a sensor period"
  ${POIPLAN_EXE} fly ${FLY_CONFIG} --set fly.step=0.5 --out ${FLY_OUT}/bad)
poiplan_cli_test(fly_missing_config_exits_2 2 "cannot read configuration '.*no_such.yaml'"
  ${POIPLAN_EXE} fly ${CMAKE_CURRENT_SOURCE_DIR}/no_such.yaml --out ${FLY_OUT}/bad)
