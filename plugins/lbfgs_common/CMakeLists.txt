# NLopt's L-BFGS on the spline objective, shared by nlopt_lbfgs and ego_rebound (the baseline
# minimises its rebound objective with the same solver); NLopt stays private to this library
# and the plugins that link it.
find_package(NLopt REQUIRED)
add_library(poiplan_lbfgs_common STATIC lbfgs_solve.cpp lbfgs.cpp)
target_include_directories(poiplan_lbfgs_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_lbfgs_common PUBLIC poiplan_optim_common PRIVATE NLopt::nlopt poiplan_warnings)
set_target_properties(poiplan_lbfgs_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(POIPLAN_BUILD_TESTS)
  poiplan_add_test(lbfgs_common_tests SOURCES tests/test_lbfgs_solver.cpp
                   LIBRARIES poiplan_lbfgs_common)
endif()
