# The heuristic map: algorithm code in a static core (linked by the unit tests
# and the benchmarks), the plugin shared object is only its registration.
add_library(poiplan_heuristic_map_core STATIC distance_band.cpp poi_set.cpp heuristic_map.cpp)
target_include_directories(poiplan_heuristic_map_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_heuristic_map_core PUBLIC poiplan_map_common PRIVATE poiplan_warnings)
set_target_properties(poiplan_heuristic_map_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

poiplan_add_plugin(heuristic_map SOURCES plugin.cpp LIBRARIES poiplan_heuristic_map_core)

if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(heuristic_map_tests SOURCES tests/test_distance_band.cpp tests/test_poi_set.cpp
                   tests/test_heuristic_map.cpp LIBRARIES poiplan_heuristic_map_core)
endif()
