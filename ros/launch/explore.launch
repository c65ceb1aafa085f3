<!-- gvdtg exploration next to a SLAM node (publishing /map and map -> base_link via TF) and
     move_base (its action server; goal_interface:=simple uses move_base_simple/goal). Example:
       roslaunch gvdtg explore.launch planner:=gvdtg rviz:=true -->
<launch>
  <arg name="planner" default="gvdtg"/>
  <arg name="params_file" default=""/>
  <arg name="global_frame" default="map"/>
  <arg name="robot_base_frame" default="base_link"/>
  <arg name="planner_frequency" default="1.0"/>
  <arg name="planner_only" default="false"/>
  <arg name="return_home" default="false"/>
  <arg name="map_topic" default="map"/>
  <arg name="goal_interface" default="action"/>
  <arg name="goal_update_distance" default="0.25"/>
  <arg name="goal_topic" default="move_base_simple/goal"/>
  <arg name="rviz" default="false"/>

  <node pkg="gvdtg" type="gvdtg_explore" name="gvdtg_explore" output="screen" required="true">
    <param name="planner" value="$(arg planner)"/>
    <param name="params_file" value="$(arg params_file)"/>
    <param name="global_frame" value="$(arg global_frame)"/>
    <param name="robot_base_frame" value="$(arg robot_base_frame)"/>
    <param name="planner_frequency" value="$(arg planner_frequency)"/>
    <param name="progress_timeout" value="30.0"/>
    <param name="transform_tolerance" value="0.3"/>
    <param name="visualize" value="true"/>
    <param name="robot_radius" value="0.105"/>
    <param name="occupied_threshold" value="65"/>
    <param name="free_threshold" value="25"/>
    <param name="planner_only" value="$(arg planner_only)"/>
    <param name="return_home" value="$(arg return_home)"/>
    <param name="goal_interface" value="$(arg goal_interface)"/>
    <param name="goal_update_distance" value="$(arg goal_update_distance)"/>
    <param name="goal_topic" value="$(arg goal_topic)"/>
    <remap from="map" to="$(arg map_topic)"/>
    <remap from="map_updates" to="$(arg map_topic)_updates"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find gvdtg)/rviz/explore.rviz"/>
</launch>
