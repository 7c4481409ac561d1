# An outside project's plugin, built only against an installed poiplan.
cmake_minimum_required(VERSION 3.16)
project(poiplan_example_plugin LANGUAGES CXX)
find_package(poiplan REQUIRED)
poiplan_add_plugin(example_optimizer SOURCES example_optimizer.cpp)
