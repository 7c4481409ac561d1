# Google Benchmark kernels. Run: build/bin/poiplan_benchmarks --benchmark_filter=...
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(poiplan_benchmarks ${BENCH_SOURCES})
target_link_libraries(poiplan_benchmarks PRIVATE poiplan_experiments poiplan_sim poiplan_io poiplan_warnings benchmark::benchmark benchmark::benchmark_main)
# bench_maps.cpp measures the map plugins' cores directly.
target_link_libraries(poiplan_benchmarks PRIVATE poiplan_heuristic_map_core poiplan_esdf_map_core
                      poiplan_point_map_core)
# bench_search.cpp measures the searcher plugins' cores directly (in the heuristic map).
target_link_libraries(poiplan_benchmarks PRIVATE poiplan_hybrid_astar_core poiplan_grid_search_core
                      poiplan_heuristic_map_core)
if(TARGET poiplan_ompl_core)
  target_link_libraries(poiplan_benchmarks PRIVATE poiplan_ompl_core)
  target_compile_definitions(poiplan_benchmarks PRIVATE POIPLAN_BENCH_WITH_OMPL)
endif()
