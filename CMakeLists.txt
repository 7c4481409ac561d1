cmake_minimum_required(VERSION 3.16)
project(poiplan VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Plugin-based UAV motion planning: POI-guided heuristic mapping and baselines")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(POIPLAN_BUILD_TESTS "Build the test suite" ON)
option(POIPLAN_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(POIPLAN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(POIPLAN_FUZZ "Also build libFuzzer binaries of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)
option(POIPLAN_WERROR "Treat warnings as errors" OFF)
option(POIPLAN_CCACHE "Compile through ccache when it is installed" ON)
# ccache makes a rebuild of unchanged sources (a second clone, the sanitizer build after a
# branch switch) cost seconds; scripts/setup.sh sets CCACHE_BASEDIR so that clones share it.
if(POIPLAN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(POIPLAN_CCACHE_PROGRAM ccache)
  if(POIPLAN_CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER ${POIPLAN_CCACHE_PROGRAM})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${POIPLAN_CCACHE_PROGRAM})
  endif()
endif()

include(GNUInstallDirs)
# Layout of the build tree mirrors the install tree so that the plugin search
# (next to libpoiplan: <libdir>/poiplan/plugins) works in both.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(POIPLAN_PLUGIN_SUBDIR poiplan/plugins)
set(POIPLAN_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/${POIPLAN_PLUGIN_SUBDIR})
set(POIPLAN_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/${POIPLAN_PLUGIN_INSTALL_DIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_library(poiplan_warnings INTERFACE)
target_compile_options(poiplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                       $<$<BOOL:${POIPLAN_WERROR}>:-Werror>)
if(POIPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer: every library is instrumented for coverage and built with ASan and UBSan; the
# fuzz targets link -fsanitize=fuzzer (tests/fuzz). The replay drivers are built in any case.
set(POIPLAN_FUZZ_LIBFUZZER OFF)
if(POIPLAN_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(POIPLAN_FUZZ_LIBFUZZER ON)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
  else()
    message(WARNING "POIPLAN_FUZZ needs clang (CXX=clang++-16); with ${CMAKE_CXX_COMPILER_ID} "
                    "only the replay drivers of tests/fuzz are built")
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)
find_package(fcl REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(poiplanPlugin)

add_subdirectory(framework)
if(POIPLAN_BUILD_TESTS)
  enable_testing()
  # Included here so that every folder below sees the module's variables.
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests/support)
endif()
add_subdirectory(plugins)
add_subdirectory(apps)
if(POIPLAN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
add_subdirectory(python)  # `import poiplan`, when pybind11 is found (docs/python.md)
if(POIPLAN_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  endif()
endif()

# --- install: headers, libraries, poiplan, bundled plugins and a CMake package ---
include(CMakePackageConfigHelpers)
# Each library installs its own targets file (framework/CMakeLists.txt), one per component.
# The contract suites and the header-only support they need, for poiplan_add_contract_tests().
set(POIPLAN_CONTRACTS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/poiplan/contracts)
configure_package_config_file(cmake/poiplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/poiplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poiplan
  PATH_VARS POIPLAN_PLUGIN_INSTALL_DIR POIPLAN_CONTRACTS_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/poiplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/poiplanConfig.cmake ${PROJECT_BINARY_DIR}/poiplanConfigVersion.cmake
        cmake/poiplanPlugin.cmake cmake/poiplanContracts.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poiplan)
install(FILES tests/contracts/map_contract_test.cpp tests/contracts/searcher_contract_test.cpp
        tests/contracts/optimizer_contract_test.cpp tests/support/contract_support.hpp
        tests/support/reference_map.hpp DESTINATION ${POIPLAN_CONTRACTS_INSTALL_DIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/poiplan/configs)
# The documentation and the example plugin project (docs/plugin-guide.md builds it), so that a
# user with only the prefix has the guide next to the headers and the suites.
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES tests/out_of_tree/CMakeLists.txt tests/out_of_tree/example_optimizer.cpp
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/example)
