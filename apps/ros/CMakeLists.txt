# poiplan_node, the ROS 1 node (docs/ros.md). Built when Debian's ROS 1 libraries are found
# (pkg-config files of roscpp and tf2_ros, the message headers); no catkin workspace needed.
# Without them, or with POIPLAN_SANITIZE (ROS's libraries are not built with it), the node is
# skipped with one configure line and its test (tests/ros) reports SKIP.
set(POIPLAN_ROS_NODE OFF CACHE INTERNAL "")
# The message conversions (msg_convert.cpp) need the message headers only, no ROS library: they
# are built, and fuzzed (tests/fuzz), also in the sanitizer and fuzz builds, where the node is not.
find_path(POIPLAN_ROS_MSG_INCLUDE sensor_msgs/PointCloud2.h PATHS /opt/ros/noetic/include)
find_path(POIPLAN_ROS_CPP_INCLUDE ros/serialization.h PATHS /opt/ros/noetic/include)
foreach(header nav_msgs/Odometry.h geometry_msgs/PoseStamped.h sensor_msgs/CameraInfo.h)
  string(MAKE_C_IDENTIFIER ${header} _var)
  find_path(POIPLAN_ROS_MSG_${_var} ${header} PATHS /opt/ros/noetic/include)
  if(NOT POIPLAN_ROS_MSG_${_var})
    set(POIPLAN_ROS_MSG_INCLUDE POIPLAN_ROS_MSG_INCLUDE-NOTFOUND)
  endif()
endforeach()
if(POIPLAN_ROS_MSG_INCLUDE AND POIPLAN_ROS_CPP_INCLUDE)
  add_library(poiplan_ros_convert STATIC msg_convert.cpp)
  target_include_directories(poiplan_ros_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(poiplan_ros_convert SYSTEM PUBLIC ${POIPLAN_ROS_MSG_INCLUDE}
                             ${POIPLAN_ROS_CPP_INCLUDE})
  target_link_libraries(poiplan_ros_convert PUBLIC poiplan_core PRIVATE poiplan_warnings)
endif()
if(POIPLAN_FUZZ)
  set(POIPLAN_ROS_SKIP_REASON "POIPLAN_FUZZ is ON (a fuzz build); build without it" CACHE INTERNAL "")
  message(STATUS "poiplan: ROS node not built: ${POIPLAN_ROS_SKIP_REASON}")
  return()
endif()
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
target_link_libraries(poiplan_node PRIVATE poiplan_ros_convert poiplan_experiments poiplan_sim
                      poiplan_warnings PkgConfig::POIPLAN_ROS)
install(TARGETS poiplan_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# A ROS package "poiplan" for roslaunch and rosrun, found through ROS_PACKAGE_PATH: in the build
# tree build/ros/poiplan, installed <prefix>/share/poiplan/ros/poiplan. It holds package.xml,
# the launch file, the bundled configuration and a link to the node (roslaunch looks for a
# node's executable inside its package's folder).
set(POIPLAN_ROS_PACKAGE_DIR ${PROJECT_BINARY_DIR}/ros/poiplan CACHE INTERNAL "")
configure_file(package.xml.in ${POIPLAN_ROS_PACKAGE_DIR}/package.xml @ONLY)
configure_file(poiplan.launch ${POIPLAN_ROS_PACKAGE_DIR}/poiplan.launch COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/configs/ros/depth_camera.yaml
               ${POIPLAN_ROS_PACKAGE_DIR}/configs/depth_camera.yaml COPYONLY)
add_custom_command(TARGET poiplan_node POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:poiplan_node>
                           ${POIPLAN_ROS_PACKAGE_DIR}/poiplan_node)
set(_ros_share ${CMAKE_INSTALL_DATADIR}/poiplan/ros/poiplan)
install(FILES ${POIPLAN_ROS_PACKAGE_DIR}/package.xml poiplan.launch DESTINATION ${_ros_share})
install(FILES ${PROJECT_SOURCE_DIR}/configs/ros/depth_camera.yaml DESTINATION ${_ros_share}/configs)
install(CODE "file(CREATE_LINK \${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/poiplan_node
                  \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${_ros_share}/poiplan_node SYMBOLIC)")
