add_subdirectory(plugins)

get_property(POIPLAN_BUNDLED_PLUGINS GLOBAL PROPERTY POIPLAN_BUNDLED_PLUGINS)

# Contract suites: each tests/contracts/*_test.cpp is one executable that runs
# every bundled plugin of a kind through the same checks, loaded with dlopen
# from the build tree exactly as `poiplan` loads them.
# Integration tests (tests/integration/*_test.cpp) run whole plans the same way.
file(GLOB CONTRACT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/contracts/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp)
foreach(src ${CONTRACT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # The integration tests run whole jobs (experiments); the contract suites need the core only.
  if(src MATCHES "/integration/")
    poiplan_add_test(${name} SOURCES ${src} LIBRARIES poiplan_experiments)
  else()
    poiplan_add_test(${name} SOURCES ${src})
  endif()
  if(POIPLAN_BUNDLED_PLUGINS)
    add_dependencies(${name} ${POIPLAN_BUNDLED_PLUGINS})
  endif()
endforeach()
# The optimizer suite also shows that its rules catch the test plugin's faults.
add_dependencies(optimizer_contract_test test_components)

# One executable per framework library (tests/<library>/test_*.cpp), linked to that library
# (and what it needs) only.
set(io_test_libraries poiplan_io)
set(sim_test_libraries poiplan_sim fcl)
set(render_test_libraries poiplan_render poiplan_sim PkgConfig::CAIRO nlohmann_json::nlohmann_json)  # sim: the tests draw against ground truth
set(experiments_test_libraries poiplan_experiments PkgConfig::CAIRO)
set(core_test_libraries fcl)  # the reference of the exact capsule-box test
foreach(library core io sim render experiments)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${library}/test_*.cpp)
  poiplan_add_test(${library}_tests SOURCES ${sources} LIBRARIES ${${library}_test_libraries})
  add_dependencies(${library}_tests test_components test_bad_version test_bad_size
                   test_bad_fingerprint test_no_entry)
endforeach()

# Command-line contract: exit statuses and messages of the real `poiplan`.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(CLI_DATA ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set(POIPLAN_EXE $<TARGET_FILE:poiplan>)
set(TP --plugin-path ${TEST_PLUGIN_DIR})
# Runs whose verdict must not depend on the machine's speed get no wall-clock budget: node,
# iteration and loop counts end the work (docs/testing.md). UNTIMED_PLANNER is for the test
# plugins, whose searcher has no budget of its own.
set(UNTIMED_PLANNER --set planner.time_budget_ms=0)
set(UNTIMED ${UNTIMED_PLANNER} --set searcher.params.time_budget_ms=0)
function(poiplan_cli_test name code regex)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} ${code} "${regex}" -- ${ARGN})
  # Generous: a limit only to end a hang, never a verdict on speed.
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 300)
endfunction()
poiplan_cli_test(plugins_lists_test_plugins 0 "test_map.*test_components" ${POIPLAN_EXE} ${TP} plugins)
poiplan_cli_test(describe_prints_table 0 "d_map +double +0.5 +m +\\[0, 10\\]" ${POIPLAN_EXE} ${TP} plugins --describe test_map)
poiplan_cli_test(describe_unknown 2 "no plugin named 'test_mpa'; did you mean 'test_map'" ${POIPLAN_EXE} ${TP} plugins --describe test_mpa)
poiplan_cli_test(check_ok 0 "good.yaml: OK" ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml)
poiplan_cli_test(check_misspelled_key 2 "--set map.params.d_mapp=0.3: map.params.d_mapp: unknown key for map plugin 'test_map'; did you mean 'd_map'"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set map.params.d_mapp=0.3)
poiplan_cli_test(check_misspelled_key_in_file 2 "misspelled.yaml:6: map.params.d_mapp: unknown key.*did you mean 'd_map'"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/misspelled.yaml)
poiplan_cli_test(check_wrong_type 2 "wrong_type.yaml:6: map.params.d_map: = 'half' is not a number; expected double \\[0, 10\\] m"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/wrong_type.yaml)
poiplan_cli_test(check_out_of_range 2 "--set map.params.d_map=-1: map.params.d_map: = -1 is out of range: allowed \\[0, 10\\] m"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set map.params.d_map=-1)
poiplan_cli_test(check_set_overrides 0 "d_map: 0.25"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set map.params.d_map=0.25 --print)
poiplan_cli_test(check_missing_plugin 2 "map.plugin: no map plugin named 'test_mpa'; did you mean 'test_map'.*folders searched: .*--plugin-path"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set map.plugin=test_mpa)
poiplan_cli_test(check_malformed_yaml 2 "malformed.yaml:[0-9]+:[0-9]+: malformed YAML"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/malformed.yaml)
poiplan_cli_test(check_missing_file 2 "cannot read configuration '.*nope.yaml'"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/nope.yaml)
poiplan_cli_test(check_unknown_section 2 "unknown section; did you mean 'vehicle'"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set vehicel.max_vel=2)
poiplan_cli_test(check_plugin_validation 2 "map plugin 'test_map': label 'b' needs count > 0"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set map.params.label=b)
# Keys that are a word or a number are checked when the configuration loads, with the place
# (`poiplan check` said OK to these before; only a plan or a flight refused them).
poiplan_cli_test(check_bad_preferred_z 2
                 "--set planner.preferred_z=high: planner.preferred_z: = 'high' is not allowed: 'none' \\(no preferred altitude\\) or metres"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set planner.preferred_z=high)
poiplan_cli_test(check_bad_start_yaw 2
                 "--set fly.start_yaw=north: fly.start_yaw: = 'north' is not allowed: 'goal' \\(facing the goal\\) or degrees in \\[-360, 360\\]"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set fly.start_yaw=north)
poiplan_cli_test(check_bad_choice 2 "map.params.label: = c is not allowed: one of: a, b"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set map.params.label=c)
poiplan_cli_test(check_bad_poi_radius 2 "--set planner.poi_radius=far: planner.poi_radius: = 'far' is not allowed: one of band"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set planner.poi_radius=far)
poiplan_cli_test(check_bad_set_syntax 2 "--set 'd_map': expected KEY=VALUE"
                 ${POIPLAN_EXE} ${TP} check ${CLI_DATA}/good.yaml --set d_map)
poiplan_cli_test(bad_arguments 2 "" ${POIPLAN_EXE} frobnicate)
poiplan_cli_test(bad_plugin_refused_in_listing 0 "refused: .*interface version 999 does not match the host's 8"
                 ${POIPLAN_EXE} --plugin-path ${TEST_BAD_PLUGIN_DIR} plugins)

# The libraries depend only downward and no framework file includes itself round a cycle.
add_subdirectory(ros)  # the ROS node's integration test
add_subdirectory(browser)  # view.html in headless Chromium
add_subdirectory(fuzz)  # fuzz targets: fuzz.* replays their corpora and mutations

add_test(NAME source.layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/layering.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(source.layering PROPERTIES PASS_REGULAR_EXPRESSION "PASS")

# An outside project builds a plugin with find_package(poiplan) against an installed copy.
add_test(NAME install.out_of_tree_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/run.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree)
set_tests_properties(install.out_of_tree_plugin PROPERTIES TIMEOUT 600)
# Faulty plugins built out of tree fail the installed suites with the rule and their name.
add_test(NAME install.faulty_plugins_fail_the_suites
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/faulty.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.faulty_plugins_fail_the_suites PROPERTIES TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "PASS")
include(cli/scene_tests.cmake)

# The docs' configuration reference is generated from the schemas; keep it equal.
# Regenerate the reference with `poiplan plugins --markdown` when a schema changes.
option(POIPLAN_CHECK_DOCS_REFERENCE "check docs/configuration.md against the schemas" ON)
if(POIPLAN_CHECK_DOCS_REFERENCE)
  add_test(NAME docs.configuration_reference_up_to_date
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reference_up_to_date.sh $<TARGET_FILE:poiplan>
                   ${PROJECT_SOURCE_DIR}/docs/configuration.md)
endif()
# Every shipped configuration loads its plugins and passes validation.
file(GLOB SHIPPED_CONFIGS RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/configs/*.yaml ${PROJECT_SOURCE_DIR}/configs/*/*.yaml)
foreach(cfg ${SHIPPED_CONFIGS})
  poiplan_cli_test(shipped_config.${cfg} 0 ": OK" ${POIPLAN_EXE} check ${PROJECT_SOURCE_DIR}/${cfg})
endforeach()
include(cli/plan_tests.cmake)
include(cli/fly_tests.cmake)
include(cli/bench_tests.cmake)
include(cli/contract_tests.cmake)
