# Shared code of the searcher plugins (not a plugin itself): polynomial roots,
# exact dynamic-limit checks of polynomial segments, the d_sear clearance check,
# POI recording, the time parameterisation of geometric paths and the coarse
# distance-to-goal field of the obstacle-aware heuristics.
# Used by grid_search, hybrid_astar and ompl_planners (plugins/CMakeLists.txt
# adds *_common folders first).
add_library(poiplan_search_common STATIC
  src/polynomial.cpp
  src/dynamic_limits.cpp
  src/clearance.cpp
  src/poi_recorder.cpp
  src/time_parameterization.cpp
  src/searcher_config.cpp
  src/coarse_distance_field.cpp
  src/grid_astar.cpp
  src/free_path_field.cpp
  src/search_run.cpp)
target_include_directories(poiplan_search_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(poiplan_search_common PUBLIC poiplan_core PRIVATE poiplan_warnings)
set_target_properties(poiplan_search_common PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(search_common_tests
    SOURCES tests/test_polynomial.cpp tests/test_dynamic_limits.cpp tests/test_time_parameterization.cpp
            tests/test_poi_recorder.cpp tests/test_reference_map.cpp
            tests/test_coarse_distance_field.cpp tests/test_clearance.cpp
            tests/test_free_path_field.cpp
    LIBRARIES poiplan_search_common)
endif()
