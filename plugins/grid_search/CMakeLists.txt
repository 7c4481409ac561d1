# grid_search: one shared object with two searchers, `astar` and `jps`.
add_library(poiplan_grid_search_core STATIC grid_search.cpp jps_rules.cpp search_grid.cpp)
target_include_directories(poiplan_grid_search_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_grid_search_core PUBLIC poiplan_search_common PRIVATE poiplan_warnings)

poiplan_add_plugin(grid_search SOURCES plugin.cpp LIBRARIES poiplan_grid_search_core)

if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(grid_search_tests
    SOURCES tests/test_jps_rules.cpp tests/test_grid_search.cpp tests/test_grid_astar.cpp
    LIBRARIES poiplan_grid_search_core)
endif()
