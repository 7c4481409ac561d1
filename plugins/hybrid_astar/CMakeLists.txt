# hybrid_astar: the paper's improved kinodynamic A* (§3.3.1, Algorithm 2).
add_library(poiplan_hybrid_astar_core STATIC hybrid_astar.cpp pontryagin_heuristic.cpp)
target_include_directories(poiplan_hybrid_astar_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_hybrid_astar_core PUBLIC poiplan_search_common PRIVATE poiplan_warnings)

poiplan_add_plugin(hybrid_astar SOURCES plugin.cpp LIBRARIES poiplan_hybrid_astar_core)

if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(hybrid_astar_tests
    SOURCES tests/test_pontryagin_heuristic.cpp tests/test_hybrid_astar.cpp
    LIBRARIES poiplan_hybrid_astar_core)
endif()
