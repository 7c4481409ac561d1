<!-- poiplan_node with a bundled configuration (docs/ros.md).
     ROS_PACKAGE_PATH must hold the build tree's ros/ folder (build/ros) or the install's
     share/poiplan/ros, where the package "poiplan" lives:
       ROS_PACKAGE_PATH=$PWD/build/ros roslaunch poiplan poiplan.launch
       roslaunch poiplan poiplan.launch config:=$PWD/configs/ros/depth_camera.yaml depth:=/camera/depth/image_raw -->
<launch>
  <arg name="config" default="$(find poiplan)/configs/depth_camera.yaml"/>
  <arg name="overrides" default=""/>          <!-- "map.params.d_map=0.3;fly.horizon=7" -->
  <arg name="frame_id" default="world"/>
  <arg name="depth" default="camera/depth/image_rect_raw"/>
  <arg name="camera_info" default="camera/depth/camera_info"/>
  <arg name="cloud" default="cloud"/>
  <arg name="odom" default="odom"/>
  <arg name="goal" default="/move_base_simple/goal"/>
  <arg name="use_tf" default="true"/>
  <node name="poiplan_node" pkg="poiplan" type="poiplan_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="overrides" value="$(arg overrides)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="depth_topic" value="$(arg depth)"/>
    <param name="camera_info_topic" value="$(arg camera_info)"/>
    <param name="cloud_topic" value="$(arg cloud)"/>
    <param name="odom_topic" value="$(arg odom)"/>
    <param name="goal_topic" value="$(arg goal)"/>
    <param name="use_tf" value="$(arg use_tf)"/>
    <rosparam param="sensor_offset">[0.0, 0.0, 0.0]</rosparam>
    <param name="setpoint_rate" value="50"/>
  </node>
</launch>
