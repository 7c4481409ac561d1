# poiplan_add_contract_tests(<plugin target> KIND map|searcher|optimizer [NAME plugin-name]
#                            [PARAMS key=value...])
#
# Runs poiplan's contract suite for KIND on a plugin this project builds with
# poiplan_add_plugin(): builds the installed suite (share/poiplan/contracts) with GoogleTest
# against the installed poiplan, with the plugin's name, its build folder and PARAMS compiled
# in, and adds each of the suite's checks as a ctest named after the plugin,
# contract.<KIND>.<Suite>.<check>/<NAME>; a failure is one line naming the plugin and the rule it
# broke, and a call into the plugin that has not returned after 20 s (the suites' hang guard,
# POIPLAN_CONTRACT_HANG_GUARD_S) fails its check. NAME is the
# name in the plugin's manifest (default: the target's name); PARAMS override the plugin's
# defaults for every check (the suites' scenes use 0.1 m voxels and d_sear 0.2 m; the map and
# searcher suites a 0.5 m band, the optimizer suite a 1 m band).
# Call enable_testing() (or include(CTest)) in the top-level CMakeLists.txt; GoogleTest is looked
# for only here, so that a plugin build that adds no contract tests does not need it.
#
#   poiplan_add_plugin(my_smoother SOURCES smoother.cpp)
#   enable_testing()
#   poiplan_add_contract_tests(my_smoother KIND optimizer PARAMS iterations=20)
#
# The same executable tests another plugin when run with POIPLAN_CONTRACT_PLUGIN,
# POIPLAN_CONTRACT_PLUGIN_PATH and POIPLAN_CONTRACT_PARAMS set (contract_support.hpp).

# The core library the suites link against: the one place that names it.
set(POIPLAN_CONTRACTS_CORE_TARGET poiplan::core)

function(poiplan_add_contract_tests target)
  cmake_parse_arguments(ARG "" "KIND;NAME" "PARAMS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "poiplan_add_contract_tests(${target}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_KIND MATCHES "^(map|searcher|optimizer)$")
    message(FATAL_ERROR "poiplan_add_contract_tests(${target}): KIND '${ARG_KIND}' is not one of "
                        "map, searcher, optimizer")
  endif()
  if(NOT TARGET ${target})
    message(FATAL_ERROR "poiplan_add_contract_tests(${target}): no such target; "
                        "add the plugin with poiplan_add_plugin(${target} ...) first")
  endif()
  set(suite "${POIPLAN_CONTRACTS_DIR}/${ARG_KIND}_contract_test.cpp")
  if(NOT EXISTS "${suite}")
    message(FATAL_ERROR "poiplan_add_contract_tests(${target}): ${suite} not found "
                        "(POIPLAN_CONTRACTS_DIR = '${POIPLAN_CONTRACTS_DIR}'); is poiplan installed?")
  endif()
  set(name ${target})
  if(ARG_NAME)
    set(name ${ARG_NAME})
  endif()
  foreach(p ${ARG_PARAMS})
    if(NOT p MATCHES "^[A-Za-z_][A-Za-z0-9_]*=")
      message(FATAL_ERROR "poiplan_add_contract_tests(${target}): PARAMS '${p}': expected KEY=VALUE")
    endif()
  endforeach()
  string(JOIN " " params ${ARG_PARAMS})

  find_package(GTest QUIET)
  if(TARGET GTest::gtest AND TARGET GTest::gtest_main)
    set(gtest GTest::gtest GTest::gtest_main)
  elseif(TARGET GTest::GTest AND TARGET GTest::Main)  # FindGTest before CMake 3.20
    set(gtest GTest::GTest GTest::Main)
  else()
    message(FATAL_ERROR "poiplan_add_contract_tests(${target}): GoogleTest not found; install it "
                        "(e.g. libgtest-dev) or point GTest_DIR / CMAKE_PREFIX_PATH at it")
  endif()
  include(GoogleTest)

  set(exe ${target}_${ARG_KIND}_contract_test)
  add_executable(${exe} "${suite}")
  target_include_directories(${exe} PRIVATE "${POIPLAN_CONTRACTS_DIR}")
  target_link_libraries(${exe} PRIVATE ${POIPLAN_CONTRACTS_CORE_TARGET} ${gtest})
  target_compile_features(${exe} PRIVATE cxx_std_17)
  target_compile_definitions(${exe} PRIVATE
    POIPLAN_CONTRACT_DEFAULT_PLUGIN="${name}"
    POIPLAN_CONTRACT_DEFAULT_PLUGIN_PATH="$<TARGET_FILE_DIR:${target}>"
    POIPLAN_CONTRACT_DEFAULT_PARAMS="${params}")
  add_dependencies(${exe} ${target})
  # NO_PRETTY_VALUES (CMake 3.18): the names are the suites' own (.../<NAME>), without gtest's
  # "# GetParam() = ..." comment, which older CMake keeps in the name.
  set(pretty "")
  if(NOT CMAKE_VERSION VERSION_LESS 3.18)
    set(pretty NO_PRETTY_VALUES)
  endif()
  gtest_discover_tests(${exe} TEST_PREFIX "contract.${ARG_KIND}." DISCOVERY_TIMEOUT 60 ${pretty}
                       PROPERTIES TIMEOUT 300)
endfunction()
