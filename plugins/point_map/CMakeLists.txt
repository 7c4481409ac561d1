# The point-map baseline: algorithm code in a static core (linked by the unit
# tests and the benchmarks), the plugin shared object is only its registration.
add_library(poiplan_point_map_core STATIC point_map.cpp)
target_include_directories(poiplan_point_map_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_point_map_core PUBLIC poiplan_map_common PRIVATE poiplan_warnings)
set_target_properties(poiplan_point_map_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

poiplan_add_plugin(point_map SOURCES plugin.cpp LIBRARIES poiplan_point_map_core)

if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(point_map_tests SOURCES tests/test_point_map.cpp
                   LIBRARIES poiplan_point_map_core)
endif()
