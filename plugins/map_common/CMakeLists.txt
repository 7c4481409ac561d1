# Shared by the map plugins (heuristic_map, esdf_map, point_map): voxel grid
# geometry, log-odds occupancy with raycasting, the common parameters and a
# k-d tree over points. Static and position independent, linked into each
# plugin's shared object.
add_library(poiplan_map_common STATIC voxel_grid.cpp occupancy_grid.cpp occupancy_map.cpp map_params.cpp
            point_kdtree.cpp occupied_bricks.cpp)
target_include_directories(poiplan_map_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_map_common PUBLIC poiplan_core PRIVATE poiplan_warnings
                      nanoflann::nanoflann)
set_target_properties(poiplan_map_common PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(map_common_tests SOURCES tests/test_voxel_grid.cpp tests/test_raycast.cpp
                   tests/test_occupancy_grid.cpp tests/test_occupied_bricks.cpp LIBRARIES poiplan_map_common)
endif()
