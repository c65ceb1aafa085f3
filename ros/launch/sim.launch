<!-- gvdtg exploration in the library's simulator, through ROS only: gvdtg_sim_node (clock, robot,
     lidar, SLAM-like growing /map, ideal move_base action server) and gvdtg_explore, on simulated
     time. Example:
       roslaunch gvdtg sim.launch map:=$PWD/maps/S1.yaml rviz:=true
     lockstep:=true makes the run independent of machine load (the clock waits for each planning
     cycle); record:=true records the topics below to bag (rosbag must be installed). -->
<launch>
  <arg name="map"/>
  <arg name="start" default=""/>
  <arg name="planner" default="gvdtg"/>
  <arg name="params_file" default=""/>
  <arg name="seed" default="1"/>
  <arg name="planner_frequency" default="1.0"/>
  <arg name="goal_interface" default="action"/>
  <arg name="goal_update_distance" default="0.25"/>
  <arg name="lockstep" default="false"/>
  <arg name="rate" default="1.0"/>
  <arg name="map_period" default="2.0"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="gvdtg_sim"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="gvdtg" type="gvdtg_sim_node" name="gvdtg_sim" output="screen" required="true">
    <param name="map" value="$(arg map)"/>
    <rosparam if="$(eval arg('start') != '')" param="start" subst_value="true">$(arg start)</rosparam>
    <param name="params_file" value="$(arg params_file)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <!-- The holds fall on the explore node's ticks. -->
    <param name="lockstep_period" value="$(eval 1.0 / float(arg('planner_frequency')))"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="map_period" value="$(arg map_period)"/>
  </node>

  <node pkg="gvdtg" type="gvdtg_explore" name="gvdtg_explore" output="screen" required="true">
    <param name="planner" value="$(arg planner)"/>
    <param name="params_file" value="$(arg params_file)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="planner_frequency" value="$(arg planner_frequency)"/>
    <param name="goal_interface" value="$(arg goal_interface)"/>
    <param name="goal_update_distance" value="$(arg goal_update_distance)"/>
    <param name="robot_radius" value="0.105"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find gvdtg)/rviz/explore.rviz"/>

  <!-- Enough to replay the run into gvdtg_explore (map, TF, clock) and to inspect it (scan,
       odometry, goals, status, plans). -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        args="-O $(arg bag) /clock /tf /tf_static /map /map_updates /scan /odom /gvdtg/status /gvdtg/path
              /gvdtg/markers /gvdtg/frontiers /gvdtg/frontier_chosen /move_base/goal /move_base/result
              /move_base/feedback /move_base/status /move_base/cancel /move_base_simple/goal /sim/path"/>
</launch>
