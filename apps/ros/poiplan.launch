<!-- poiplan_node with a bundled configuration (docs/ros.md).
     ROS_PACKAGE_PATH must hold the build tree's ros/ folder (build/ros) or the install's
     share/poiplan/ros, where the package "poiplan" lives:
       ROS_PACKAGE_PATH=$PWD/build/ros roslaunch poiplan poiplan.launch
       roslaunch poiplan poiplan.launch config:=$PWD/configs/ros/depth_camera.yaml depth:=/camera/depth/image_raw
       roslaunch poiplan poiplan.launch frame_id:=map cloud:=/pcl_render_node/cloud z_min:=0.3 z_max:=2.5
     z_min and z_max (empty: the configuration's) become ~overrides planner.z_min=... and
     planner.z_max=..., after the `overrides` argument's. -->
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
  <arg name="z_min" default=""/>              <!-- [m] planner.z_min; empty: the configuration's -->
  <arg name="z_max" default=""/>              <!-- [m] planner.z_max; empty: the configuration's -->
  <arg name="setpoint_rate" default="50"/>    <!-- [Hz] ~setpoint -->
  <arg name="status_rate" default="2"/>       <!-- [Hz] ~status (it is also published after every replan attempt) -->
  <node name="poiplan_node" pkg="poiplan" type="poiplan_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="overrides" value="$(eval ';'.join([x for x in [str(arg('overrides')),
        ('planner.z_min=' + str(arg('z_min'))) if str(arg('z_min')) != '' else '',
        ('planner.z_max=' + str(arg('z_max'))) if str(arg('z_max')) != '' else ''] if x]))"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="depth_topic" value="$(arg depth)"/>
    <param name="camera_info_topic" value="$(arg camera_info)"/>
    <param name="cloud_topic" value="$(arg cloud)"/>
    <param name="odom_topic" value="$(arg odom)"/>
    <param name="goal_topic" value="$(arg goal)"/>
    <param name="use_tf" value="$(arg use_tf)"/>
    <rosparam param="sensor_offset">[0.0, 0.0, 0.0]</rosparam>
    <param name="setpoint_rate" value="$(arg setpoint_rate)"/>
    <param name="status_rate" value="$(arg status_rate)"/>
  </node>
</launch>
