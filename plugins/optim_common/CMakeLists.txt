# Shared by the optimizer plugins: the discretised objective of Eq. (13) on
# B-spline control points, its analytic gradient, and the common parameters.
add_library(poiplan_optim_common STATIC spline_objective.cpp optimizer_params.cpp)
target_include_directories(poiplan_optim_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_optim_common PUBLIC poiplan_core PRIVATE poiplan_warnings)
set_target_properties(poiplan_optim_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(optim_common_tests SOURCES tests/test_spline_objective.cpp
                   LIBRARIES poiplan_optim_common)
endif()
