add_executable(poiplan poiplan_main.cpp plan_command.cpp reference_command.cpp fly_command.cpp bench_command.cpp view_command.cpp)
target_link_libraries(poiplan PRIVATE poiplan_experiments poiplan_sim poiplan_io poiplan_render poiplan_warnings CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
install(TARGETS poiplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(ros)  # poiplan_node, when ROS 1 is found (docs/ros.md)
