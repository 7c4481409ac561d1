# Google Benchmark kernels. Run: build/bin/poiplan_benchmarks --benchmark_filter=...
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(poiplan_benchmarks ${BENCH_SOURCES})
target_link_libraries(poiplan_benchmarks PRIVATE poiplan_framework poiplan_warnings benchmark::benchmark benchmark::benchmark_main)
