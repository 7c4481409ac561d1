# ompl_planners: the `ompl` searcher (OMPL's geometric planners). Skipped, with a
# message, where OMPL is not installed (Debian: libompl-dev).
find_package(ompl QUIET)
if(NOT OMPL_FOUND)
  message(STATUS "poiplan: OMPL not found, the `ompl` searcher is not built")
  return()
endif()

add_library(poiplan_ompl_core STATIC ompl_search.cpp)
target_include_directories(poiplan_ompl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# OMPL's and Boost's headers are not -Wshadow clean: include them as system headers.
target_include_directories(poiplan_ompl_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(poiplan_ompl_core
  PUBLIC poiplan_search_common ${OMPL_LIBRARIES}
  PRIVATE poiplan_warnings)

poiplan_add_plugin(ompl_planners SOURCES plugin.cpp LIBRARIES poiplan_ompl_core)

if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(ompl_planners_tests SOURCES tests/test_ompl_search.cpp LIBRARIES poiplan_ompl_core)
endif()
