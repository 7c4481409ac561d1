# An outside project's plugin, built only against an installed poiplan.
cmake_minimum_required(VERSION 3.16)
project(poiplan_example_plugin LANGUAGES CXX)
find_package(poiplan REQUIRED)
poiplan_add_plugin(example_optimizer SOURCES example_optimizer.cpp)

# The installed Optimizer contract suite, run on the plugin by ctest.
option(EXAMPLE_CONTRACT_TESTS "run poiplan's contract suite on the plugin" ON)
if(EXAMPLE_CONTRACT_TESTS)
  enable_testing()
  poiplan_add_contract_tests(example_optimizer KIND optimizer NAME example_smoother
                             PARAMS iterations=20)
endif()
