# Test infrastructure shared by tests/ and by the tests that live beside each
# plugin (plugins/<name>/tests). Added before plugins/ so its targets exist there.
set(TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins CACHE INTERNAL "")
set(TEST_BAD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/bad_plugins CACHE INTERNAL "")

add_library(poiplan_test_support INTERFACE)
target_include_directories(poiplan_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poiplan_test_support INTERFACE poiplan_core GTest::gtest GTest::gtest_main)
target_compile_definitions(poiplan_test_support INTERFACE
  POIPLAN_TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}"
  POIPLAN_TEST_BAD_PLUGIN_DIR="${TEST_BAD_PLUGIN_DIR}"
  POIPLAN_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  POIPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POIPLAN_SHARED_MAPS_DIR="${PROJECT_SOURCE_DIR}/../shared/maps"
  POIPLAN_BUILD_PLUGIN_DIR="${POIPLAN_PLUGIN_BUILD_DIR}")

# poiplan_add_test(NAME SOURCES src... [LIBRARIES lib...]): one GoogleTest executable.
function(poiplan_add_test NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_link_libraries(${NAME} PRIVATE poiplan_test_support poiplan_warnings ${ARG_LIBRARIES})
  # NO_PRETTY_VALUES (CMake 3.18), as the contract suites: a parameterised case is named by
  # its suite's own name generator, without gtest's "# GetParam() = ..." comment.
  set(pretty "")
  if(NOT CMAKE_VERSION VERSION_LESS 3.18)
    set(pretty NO_PRETTY_VALUES)
  endif()
  gtest_discover_tests(${NAME} DISCOVERY_TIMEOUT 60 ${pretty} PROPERTIES TIMEOUT 300)
endfunction()
