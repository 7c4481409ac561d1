# The host's checks of what plugins return (issue 13, framework/core/include/poiplan/plugin_contracts.hpp):
# the test plugins break the Searcher and Optimizer contracts on purpose (their `fault`
# parameter). Each breach is a planning failure: exit 1, one error line naming the plugin and
# the rule, and report.json written with status plugin_contract. Included at the end of
# tests/CMakeLists.txt, which defines poiplan_cli_test, POIPLAN_EXE, TP and CLI_DATA.
set(CONTRACT_OUT ${CMAKE_CURRENT_BINARY_DIR}/contract_out)
# An empty scene: the breaches are about the plugins, and the brute-force test map stays fast.
set(CONTRACT_PLAN ${POIPLAN_EXE} ${TP} plan ${CLI_DATA}/good.yaml --set scene.generator=empty
    --set scene.size=[12,12,3])
function(contract_test name regex)
  poiplan_cli_test(contract.${name} 1 "${regex}" ${CONTRACT_PLAN} --out ${CONTRACT_OUT}/${name} ${ARGN})
endfunction()
contract_test(searcher_wrong_start "searcher 'test_line' broke its contract: it starts at \\[-4.3, 0, 1.5\\], 0.7 m from the requested \\[-5, 0, 1.5\\] \\(allowed 0.001 m\\)"
              --set searcher.params.fault=wrong_start ${UNTIMED_PLANNER})
contract_test(searcher_empty "searcher 'test_line' broke its contract: success with an empty trajectory"
              --set searcher.params.fault=empty ${UNTIMED_PLANNER})
contract_test(searcher_nan "searcher 'test_line' broke its contract: the trajectory is not finite at t = "
              --set searcher.params.fault=nan ${UNTIMED_PLANNER})
contract_test(searcher_throws "searcher 'test_line' broke its contract: threw an exception: test_line failed on purpose"
              --set searcher.params.fault=throw_std ${UNTIMED_PLANNER})
contract_test(searcher_throws_non_standard "searcher 'test_line' broke its contract: threw an exception of a type that is not std::exception"
              --set searcher.params.fault=throw_int ${UNTIMED_PLANNER})
# The fault sleeps a second longer than allowed: late on any machine (a slower one only adds
# to it). The optimizer's test gives the plan 1 s, so that the instant search cannot be the
# late one even on a very busy machine (it would need more than 2 s).
contract_test(searcher_late "searcher 'test_line' broke its contract: it took [0-9.]+ ms with [0-9.]+ ms left on its deadline"
              --set searcher.params.fault=late --set planner.time_budget_ms=10)
contract_test(optimizer_empty "optimizer 'test_pass' broke its contract: it returned 0 control points"
              --set optimizer.params.fault=empty ${UNTIMED_PLANNER})
contract_test(optimizer_moved_ends "optimizer 'test_pass' broke its contract: it moved fixed control point 0 from"
              --set optimizer.params.fault=moved_ends ${UNTIMED_PLANNER})
contract_test(optimizer_stretched_knots "optimizer 'test_pass' broke its contract: it changed the knot interval from [0-9.]+ s to [0-9.]+ s"
              --set optimizer.params.fault=stretched_knots ${UNTIMED_PLANNER})
contract_test(optimizer_nan "optimizer 'test_pass' broke its contract: control point [0-9]+ is not finite"
              --set optimizer.params.fault=nan ${UNTIMED_PLANNER})
contract_test(optimizer_throws_non_standard "optimizer 'test_pass' broke its contract: threw an exception of a type that is not std::exception"
              --set optimizer.params.fault=throw_int ${UNTIMED_PLANNER})
contract_test(optimizer_late "optimizer 'test_pass' broke its contract: it took [0-9.]+ ms with [0-9.]+ ms left on its deadline"
              --set optimizer.params.fault=late --set planner.time_budget_ms=1000)
# A map's answers are checked where the host uses them: at the start and goal, along every
# trajectory it exposes obstacles of, in the safety check.
contract_test(map_nan_distance "map 'test_map' broke its contract: distance\\(\\[-5, 0, 1.5\\]\\) is valid but not finite"
              --set map.params.fault=nan_distance ${UNTIMED_PLANNER})
contract_test(map_short_gradient "map 'test_map' broke its contract: distance\\(\\[-5, 0, 1.5\\]\\) is valid \\(source long_term\\) with a gradient of length 0.5"
              --set map.params.fault=short_gradient ${UNTIMED_PLANNER})
contract_test(map_far_obstacle "map 'test_map' broke its contract: the closest obstacle to .* is .*, outside the map's bounds"
              --set map.params.fault=far_obstacle --set planner.poi_radius=band ${UNTIMED_PLANNER})
contract_test(map_throws "map 'test_map' broke its contract: threw an exception: test_map failed on purpose"
              --set map.params.fault=throw ${UNTIMED_PLANNER})
# A plugin that crashes the process is named (the signal's own exit status, 139 for SIGSEGV).
poiplan_cli_test(contract.searcher_segfault_named 139
                 "crashed with SIGSEGV \\(segmentation fault\\) inside searcher 'test_line' in search\\(\\)"
                 ${CONTRACT_PLAN} --out ${CONTRACT_OUT}/segfault --set searcher.params.fault=segfault
                 ${UNTIMED_PLANNER})
# The report is written, with the status and the message.
add_test(NAME contract.report_written
         COMMAND bash -c "grep -q '\"status\": \"plugin_contract\"' ${CONTRACT_OUT}/optimizer_moved_ends/report.json && grep -q 'moved fixed control point' ${CONTRACT_OUT}/optimizer_moved_ends/report.json && echo PASS")
set_tests_properties(contract.report_written PROPERTIES DEPENDS contract.optimizer_moved_ends
                     PASS_REGULAR_EXPRESSION "PASS")

# The installed searcher suite catches what a third party's searcher gets wrong (issue 25), run
# on the test plugin test_line:
# - it returns its straight line without a look at the deadline: the deadline rule fails, both
#   ways it is checked, naming the plugin;
# - with fault=throw_int it throws a type that is not std::exception: the failure names the
#   plugin, the rule and what was thrown, not gtest's "Unknown C++ exception".
set(SUITE_FAILS_WITH bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/suite_fails_with.sh $<TARGET_FILE:searcher_contract_test>)
add_test(NAME contract.suite_catches_a_searcher_that_never_polls
         COMMAND ${SUITE_FAILS_WITH} "*PollsItsDeadline*"
                 "searcher 'test_line' never polled its deadline"
                 "searcher 'test_line' given an expired deadline returned success.*must poll Deadline::expired\\(\\) and return kBudgetExceeded")
add_test(NAME contract.suite_names_a_searcher_that_throws
         COMMAND ${SUITE_FAILS_WITH} "*EmptyMapGivesAStraight*"
                 "searcher 'test_line' threw an exception of a type that is not std::exception; a searcher reports failure through SearchResult"
                 --not "Unknown C\\+\\+ exception")
# - with fault=wrong_start its trajectory starts 0.7 m off: each broken rule is one line with
#   the count of samples that break it, not one line per sample.
add_test(NAME contract.suite_reports_a_broken_rule_once
         COMMAND ${SUITE_FAILS_WITH} "*EmptyMapGivesAStraight*"
                 --once "in an empty map the trajectory keeps to the straight line \\(1 mm\\): broken at [0-9]+ sample\\(s\\); the first: t = 0"
                 --not "off the straight line at t")
set_tests_properties(contract.suite_catches_a_searcher_that_never_polls
                     contract.suite_names_a_searcher_that_throws
                     contract.suite_reports_a_broken_rule_once PROPERTIES TIMEOUT 300)
set_tests_properties(contract.suite_reports_a_broken_rule_once PROPERTIES
  ENVIRONMENT "POIPLAN_CONTRACT_PLUGIN=test_line;POIPLAN_CONTRACT_PLUGIN_PATH=${TEST_PLUGIN_DIR};POIPLAN_CONTRACT_PARAMS=fault=wrong_start")
set_tests_properties(contract.suite_catches_a_searcher_that_never_polls PROPERTIES
  ENVIRONMENT "POIPLAN_CONTRACT_PLUGIN=test_line;POIPLAN_CONTRACT_PLUGIN_PATH=${TEST_PLUGIN_DIR}")
set_tests_properties(contract.suite_names_a_searcher_that_throws PROPERTIES
  ENVIRONMENT "POIPLAN_CONTRACT_PLUGIN=test_line;POIPLAN_CONTRACT_PLUGIN_PATH=${TEST_PLUGIN_DIR};POIPLAN_CONTRACT_PARAMS=fault=throw_int")
