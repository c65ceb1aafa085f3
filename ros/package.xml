<?xml version="1.0"?>
<!-- Lets roslaunch find gvdtg_explore and the launch files without catkin: CMake stages this
     package in <build>/ros/gvdtg; add <build>/ros to ROS_PACKAGE_PATH. -->
<package format="2">
  <name>gvdtg</name>
  <version>0.1.0</version>
  <description>GVD-TG autonomous exploration node (gvdtg_explore)</description>
  <maintainer email="gvdtg@example.invalid">gvdtg</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>nav_msgs</depend>
  <depend>map_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>actionlib</depend>
  <depend>move_base_msgs</depend>
</package>
