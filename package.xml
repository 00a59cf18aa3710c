<?xml version="1.0"?>
<package format="2">
  <name>nonplanar_slicer</name>
  <version>0.1.0</version>
  <description>
    FDM slicer whose top shells follow the part's surface (nonplanar layers), after
    Ahlers 2018, "3D Printing of Nonplanar Layers for Smooth Surface Generation".
  </description>
  <maintainer email="dev@nonplanar-slicer.invalid">nonplanar_slicer developers</maintainer>
  <license>AGPL-3.0-or-later</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>diagnostic_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>roslib</depend>
  <depend>std_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>shape_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_srvs</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <!-- launch/demo.launch starts rviz; scripts/slice_once calls rosservice and rospack. -->
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <exec_depend>rospack</exec_depend>

  <depend>eigen</depend>
  <depend>libpolyclipping-dev</depend>
  <depend>tbb</depend>
  <depend>assimp</depend>
  <depend>yaml-cpp</depend>
  <depend>urdfdom</depend>
  <depend>fcl</depend>
  <depend>octomap</depend>
  <!-- the arm cell's IK and its URDF parser -->
  <depend>orocos_kdl</depend>
  <depend>kdl_parser</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
