# poiplan_node, the ROS 1 node (docs/ros.md). Built when Debian's ROS 1 libraries are found
# (pkg-config files of roscpp and tf2_ros, the message headers); no catkin workspace needed.
# Without them, or with POIPLAN_SANITIZE (ROS's libraries are not built with it), the node is
# skipped with one configure line and its test (tests/ros) reports SKIP.
set(POIPLAN_ROS_NODE OFF CACHE INTERNAL "")
set(_ros_packages "libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libtrajectory-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev python3-rosmaster")
if(POIPLAN_SANITIZE)
  set(POIPLAN_ROS_SKIP_REASON "POIPLAN_SANITIZE is ON (ROS 1's libraries are not built with the sanitizers); build without it" CACHE INTERNAL "")
  message(STATUS "poiplan: ROS node not built: ${POIPLAN_ROS_SKIP_REASON}")
  return()
endif()
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(POIPLAN_ROS QUIET IMPORTED_TARGET GLOBAL roscpp tf2_ros)
endif()
set(_ros_missing "")
if(NOT POIPLAN_ROS_FOUND)
  set(_ros_missing "roscpp/tf2_ros (pkg-config)")
else()
  foreach(header sensor_msgs/Image.h sensor_msgs/PointCloud2.h nav_msgs/Odometry.h
          geometry_msgs/PoseStamped.h trajectory_msgs/MultiDOFJointTrajectory.h
          visualization_msgs/MarkerArray.h diagnostic_msgs/DiagnosticArray.h)
    string(MAKE_C_IDENTIFIER ${header} _var)
    find_path(POIPLAN_ROS_${_var} ${header} PATHS ${POIPLAN_ROS_INCLUDE_DIRS})
    if(NOT POIPLAN_ROS_${_var})
      list(APPEND _ros_missing ${header})
    endif()
  endforeach()
endif()
if(_ros_missing)
  string(REPLACE ";" ", " _ros_missing "${_ros_missing}")
  set(POIPLAN_ROS_SKIP_REASON "ROS 1 not found (${_ros_missing}); Debian: apt-get install ${_ros_packages}" CACHE INTERNAL "")
  message(STATUS "poiplan: ROS node not built: ${POIPLAN_ROS_SKIP_REASON}")
  return()
endif()
set(POIPLAN_ROS_NODE ON CACHE INTERNAL "")
set(POIPLAN_ROS_SKIP_REASON "" CACHE INTERNAL "")
message(STATUS "poiplan: ROS node poiplan_node (roscpp ${POIPLAN_ROS_roscpp_VERSION})")

add_executable(poiplan_node poiplan_node.cpp)
# ROS's headers are not ours: no warnings from them.
target_include_directories(poiplan_node SYSTEM PRIVATE ${POIPLAN_ROS_INCLUDE_DIRS})
target_link_libraries(poiplan_node PRIVATE poiplan_experiments poiplan_sim poiplan_warnings
                      PkgConfig::POIPLAN_ROS)
install(TARGETS poiplan_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES poiplan.launch DESTINATION ${CMAKE_INSTALL_DATADIR}/poiplan/ros)
