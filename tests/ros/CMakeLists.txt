# The ROS integration test (run.sh): built and run when poiplan_node is (apps/ros), else SKIP.
if(NOT POIPLAN_ROS_NODE)
  add_test(NAME ros.node_integration COMMAND ${CMAKE_COMMAND} -E echo "SKIP: ${POIPLAN_ROS_SKIP_REASON}")
  set_tests_properties(ros.node_integration PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
  return()
endif()
add_executable(ros_test_driver ros_test_driver.cpp)
target_include_directories(ros_test_driver SYSTEM PRIVATE ${POIPLAN_ROS_INCLUDE_DIRS})
target_link_libraries(ros_test_driver PRIVATE poiplan_experiments poiplan_sim poiplan_warnings
                      PkgConfig::POIPLAN_ROS)
add_dependencies(ros_test_driver poiplan_node poiplan ${POIPLAN_BUNDLED_PLUGINS})
add_test(NAME ros.node_integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:poiplan_node>
                 $<TARGET_FILE:ros_test_driver> ${CMAKE_CURRENT_SOURCE_DIR}/ros_test.yaml
                 $<TARGET_FILE:poiplan> ${POIPLAN_ROS_PACKAGE_DIR})
# TIMEOUT: about 50 s with the default 2 forest legs; POIPLAN_ROS_FOREST_LEGS=10 adds ~85 s.
set_tests_properties(ros.node_integration PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
