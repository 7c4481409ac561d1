# `poiplan bench` command-line contract (issue #7); included at the end of
# tests/CMakeLists.txt, which defines poiplan_cli_test, POIPLAN_EXE, TP and CLI_DATA.
# The test plugins on a small scene keep these fast; the last test runs the
# paper reproduction script in its CI size with the bundled plugins.
set(BENCH_OUT ${CMAKE_CURRENT_BINARY_DIR}/bench_cli)
file(MAKE_DIRECTORY ${BENCH_OUT})
set(BENCH_SMALL --set scene.size=[8,8,3] --set scene.density=low --set map.params.resolution=0.2
    --set query.random_pairs=3 --set query.distance=4 --set query.min_clearance=0.4
    ${UNTIMED_PLANNER})
poiplan_cli_test(bench_writes_results 0
                 "bench bench_cli_run: 6 runs \\(2 configuration\\(s\\) x 3 trial\\(s\\)\\)"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/good.yaml ${CLI_DATA}/good.yaml@optimizer.params.d_opt=1.5
                 ${BENCH_SMALL} --name bench_cli_run --out ${BENCH_OUT}/run)
add_test(NAME cli.bench_jobs_and_shards_agree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_check.sh ${POIPLAN_EXE} ${BENCH_OUT}/check
                 ${TP} bench ${CLI_DATA}/good.yaml ${CLI_DATA}/good.yaml@optimizer.params.d_opt=1.5
                 ${BENCH_SMALL} --trials 4)
set_tests_properties(cli.bench_jobs_and_shards_agree PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "PASS")
# The scale-out of docs/performance.md: shards run by GNU parallel, merged (SKIP without parallel).
add_test(NAME cli.bench_shards_with_gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_parallel.sh ${POIPLAN_EXE} ${BENCH_OUT}/parallel
                 ${TP} bench ${CLI_DATA}/good.yaml ${CLI_DATA}/good.yaml@optimizer.params.d_opt=1.5
                 ${BENCH_SMALL} --trials 5)
set_tests_properties(cli.bench_shards_with_gnu_parallel PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
                     PASS_REGULAR_EXPRESSION "PASS")
# Every trial fails (the start is outside the map): recorded, reported, exit status 0.
poiplan_cli_test(bench_failed_trials_are_results 0 "0 succeeded, 3 did not"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/good.yaml ${BENCH_SMALL} --set query.random_pairs=0
                 --set query.start=[100,0,1.5] --trials 3 --quiet --out ${BENCH_OUT}/failing)
poiplan_cli_test(bench_unknown_key 2 "map.params.d_mapp: unknown key for map plugin 'test_map'; did you mean 'd_map'"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/good.yaml --set map.params.d_mapp=1 --out ${BENCH_OUT}/bad)
poiplan_cli_test(bench_bad_override_argument 2 "'@d_opt' is not KEY=VALUE"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/good.yaml@d_opt --out ${BENCH_OUT}/bad)
poiplan_cli_test(bench_bad_shard 2 "--shard '3/2': expected k/n with 1 <= k <= n"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/good.yaml --shard 3/2 --out ${BENCH_OUT}/bad)
poiplan_cli_test(bench_bad_vary 2 "--vary 'seeds': expected scene"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/good.yaml --vary seeds --out ${BENCH_OUT}/bad)
poiplan_cli_test(bench_needs_a_configuration 2 "give at least one configuration file"
                 ${POIPLAN_EXE} ${TP} bench --out ${BENCH_OUT}/bad)
poiplan_cli_test(bench_missing_configuration 2 "cannot read configuration '.*nope.yaml'"
                 ${POIPLAN_EXE} ${TP} bench ${CLI_DATA}/nope.yaml --out ${BENCH_OUT}/bad)
poiplan_cli_test(bench_merge_needs_bench_folders 2 "cannot read '.*bench.json'"
                 ${POIPLAN_EXE} ${TP} bench --merge ${CLI_DATA} --out ${BENCH_OUT}/bad)
# The paper's reproduction in its CI size (small scenes, one or two trials): the one
# command keeps working end to end. Results go to the build tree, not docs/.
add_test(NAME cli.reproduce_paper_ci
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/reproduce-paper.sh --ci --poiplan ${POIPLAN_EXE}
                 --out ${BENCH_OUT}/paper)
set_tests_properties(cli.reproduce_paper_ci PROPERTIES TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "wrote .*results.md")
# Issue 24's 3-D queries, short form: every searcher in a small hall and canopy, untimed.
add_test(NAME cli.structure_queries_every_searcher
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/structure_queries.sh ${POIPLAN_EXE}
                 ${BENCH_OUT}/structure ${PROJECT_SOURCE_DIR}/configs)
set_tests_properties(cli.structure_queries_every_searcher PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS")
