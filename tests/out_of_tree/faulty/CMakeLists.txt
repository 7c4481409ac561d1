# Faulty plugins of an outside project, built only against an installed poiplan, with the
# installed contract suites run on each (tests/out_of_tree/faulty.sh expects them to fail, with
# the rule and the plugin's name in one line).
cmake_minimum_required(VERSION 3.16)
project(poiplan_faulty_plugins LANGUAGES CXX)
find_package(poiplan REQUIRED)
enable_testing()
foreach(plugin sleepy_searcher throwing_searcher throwing_optimizer)
  poiplan_add_plugin(${plugin} SOURCES faulty_plugins.cpp NO_INSTALL)
  string(TOUPPER ${plugin} define)
  target_compile_definitions(${plugin} PRIVATE ${define})
endforeach()
poiplan_add_contract_tests(sleepy_searcher KIND searcher)
poiplan_add_contract_tests(throwing_searcher KIND searcher)
poiplan_add_contract_tests(throwing_optimizer KIND optimizer)
