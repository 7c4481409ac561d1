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

# The installed suites catch what a third party's plugin gets wrong (issue 25), run on the test
# plugins; each failure is one line naming the plugin and the rule it broke
# ("searcher 'test_line' broke the rule "...": how"):
# - test_line returns its straight line without a look at the deadline: the deadline rule fails,
#   both ways it is checked;
# - with fault=throw_int it throws a type that is not std::exception: the line names the call
#   and the type, not gtest's "Unknown C++ exception";
# - with fault=late it sleeps 1.1 s: under a hang guard of 0.2 s (POIPLAN_CONTRACT_HANG_GUARD_S;
#   20 s by default) the check fails naming the rule, instead of waiting;
# - with fault=wrong_start its trajectory starts 0.7 m off: each broken rule is one line with
#   the count of samples that break it, not one line per sample;
# - test_pass with fault=throw_int and test_map with fault=throw: the optimizer and map suites
#   name them too.
# tests/out_of_tree/faulty.sh runs the same on plugins built out of tree against the install.
set(SUITE_FAILS_WITH bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/suite_fails_with.sh)
set(NO_THROW_RULE "broke the rule \"no exception escapes a call into the plugin \\(report failure in the result\\)\"")
function(suite_fails_with name suite plugin params)
  add_test(NAME contract.${name} COMMAND ${SUITE_FAILS_WITH} $<TARGET_FILE:${suite}> ${ARGN})
  set_tests_properties(contract.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
    "POIPLAN_CONTRACT_PLUGIN=${plugin};POIPLAN_CONTRACT_PLUGIN_PATH=${TEST_PLUGIN_DIR};POIPLAN_CONTRACT_PARAMS=${params}")
endfunction()
suite_fails_with(suite_catches_a_searcher_that_never_polls searcher_contract_test test_line ""
  "*PollsItsDeadline*"
  --once "searcher 'test_line' broke the rule \"a searcher polls its deadline while it works\": it never called Deadline::expired\\(\\)"
  --once "searcher 'test_line' broke the rule \"a deadline that has expired ends the search with kBudgetExceeded\": given Deadline::expiredNow\\(\\) it returned success")
suite_fails_with(suite_names_a_searcher_that_throws searcher_contract_test test_line fault=throw_int
  "*EmptyMapGivesAStraight*"
  --once "searcher 'test_line' ${NO_THROW_RULE}: search\\(\\) threw a non-standard exception \\(int\\), not derived from std::exception"
  --not "Unknown C\\+\\+ exception")
suite_fails_with(suite_ends_a_searcher_that_does_not_return searcher_contract_test test_line fault=late
  "*EmptyMapGivesAStraight*"
  --once "searcher 'test_line' broke the rule \"a call into the plugin returns\": search\\(\\) did not return within 0.2 s")
set_property(TEST contract.suite_ends_a_searcher_that_does_not_return APPEND PROPERTY ENVIRONMENT
             "POIPLAN_CONTRACT_HANG_GUARD_S=0.2")
suite_fails_with(suite_reports_a_broken_rule_once searcher_contract_test test_line fault=wrong_start
  "*EmptyMapGivesAStraight*"
  --once "searcher 'test_line' broke the rule \"in an empty map the trajectory keeps to the straight line \\(1 mm\\)\": broken at [0-9]+ sample\\(s\\); the first: t = 0 s"
  --not "off the straight line at t")
suite_fails_with(suite_names_an_optimizer_that_throws optimizer_contract_test test_pass fault=throw_int
  "*KeepsTheContractOnAnEmptyMap*"
  --once "optimizer 'test_pass' ${NO_THROW_RULE}: optimize\\(\\) threw a non-standard exception \\(int\\), not derived from std::exception"
  --not "Unknown C\\+\\+ exception")
suite_fails_with(suite_names_a_map_that_throws map_contract_test test_map fault=throw
  "*DistanceMatchesBruteForce*"
  --once "map 'test_map' ${NO_THROW_RULE}: a call into it threw std::logic_error: \"test_map failed on purpose\""
  --not "C\\+\\+ exception with description")
# The test names carry the plugin's own name, and no instantiation prefix such as "Bundled/".
add_test(NAME contract.suite_test_names_carry_the_plugin
         COMMAND bash -c "$<TARGET_FILE:searcher_contract_test> --gtest_list_tests | grep -q 'EmptyMapGivesAStraightFeasibleTrajectory/test_line ' && ! $<TARGET_FILE:searcher_contract_test> --gtest_list_tests | grep -q Bundled && echo PASS")
set_tests_properties(contract.suite_test_names_carry_the_plugin PROPERTIES PASS_REGULAR_EXPRESSION "PASS"
  ENVIRONMENT "POIPLAN_CONTRACT_PLUGIN=test_line;POIPLAN_CONTRACT_PLUGIN_PATH=${TEST_PLUGIN_DIR}")

# Every plugin exports its entry point alone (poiplan_add_plugin's version script; issue 25).
add_test(NAME contract.plugins_export_only_their_entry_point
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plugin_symbols.sh ${POIPLAN_PLUGIN_BUILD_DIR}
                 ${TEST_PLUGIN_DIR} ${TEST_BAD_PLUGIN_DIR})
set_tests_properties(contract.plugins_export_only_their_entry_point PROPERTIES PASS_REGULAR_EXPRESSION "PASS")
