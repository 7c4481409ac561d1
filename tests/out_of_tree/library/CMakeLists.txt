# docs/library.md's example, built against an installed poiplan (tests/out_of_tree/run.sh
# extracts the program from the document, so that what the reader sees is what compiles).
cmake_minimum_required(VERSION 3.16)
project(poiplan_library_example LANGUAGES CXX)
find_package(poiplan REQUIRED COMPONENTS io)
add_executable(plan_once plan_once.cpp)
target_link_libraries(plan_once PRIVATE poiplan::core poiplan::io)
