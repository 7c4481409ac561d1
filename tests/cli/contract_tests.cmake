# The host's checks of what plugins return (issue 13, framework/include/poiplan/plugin_contracts.hpp):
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
contract_test(optimizer_nan "optimizer 'test_pass' broke its contract: control point [0-9]+ is not finite"
              --set optimizer.params.fault=nan ${UNTIMED_PLANNER})
contract_test(optimizer_throws_non_standard "optimizer 'test_pass' broke its contract: threw an exception of a type that is not std::exception"
              --set optimizer.params.fault=throw_int ${UNTIMED_PLANNER})
contract_test(optimizer_late "optimizer 'test_pass' broke its contract: it took [0-9.]+ ms with [0-9.]+ ms left on its deadline"
              --set optimizer.params.fault=late --set planner.time_budget_ms=1000)
# The report is written, with the status and the message.
add_test(NAME contract.report_written
         COMMAND bash -c "grep -q '\"status\": \"plugin_contract\"' ${CONTRACT_OUT}/optimizer_moved_ends/report.json && grep -q 'moved fixed control point' ${CONTRACT_OUT}/optimizer_moved_ends/report.json && echo PASS")
set_tests_properties(contract.report_written PROPERTIES DEPENDS contract.optimizer_moved_ends
                     PASS_REGULAR_EXPRESSION "PASS")
