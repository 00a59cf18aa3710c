<!--
  The arm cell in rviz: slicer_node slices, arm_trajectory turns each job's toolpath into the
  UR5e's (and the extruder's) JointTrajectory commands, arm_follower plays the arm's command as
  joint states (a stand-in for the cell's joint_trajectory_controller) and puts print_bed in the
  arm's base frame, robot_state_publisher poses the arm for rviz (rviz/arm.rviz).
    roslaunch nonplanar_slicer arm_demo.launch [rviz:=false] [mesh:=/path/part.stl] [speed:=10]
        [bed_pose:="[0.3, -0.1, 0.0, 0.0, 0.0, 0.0]"]
-->
<launch>
  <arg name="rviz" default="true"/>
  <arg name="mesh" default="$(find nonplanar_slicer)/models/quarter_sphere.stl"/>
  <arg name="slice" default="true" doc="slice $(arg mesh) once at start-up"/>
  <arg name="speed" default="10" doc="playback speed, multiple of the trajectory's time"/>
  <arg name="bed_pose" default="[0.3, -0.1, 0.0, 0.0, 0.0, 0.0]" doc="print_bed in base_link: x y z (m) roll pitch yaw (rad)"/>

  <!-- The slicer checks the nonplanar shells with the arm's tool swept about the nozzle axis. -->
  <node pkg="nonplanar_slicer" type="slicer_node" name="slicer_node" output="screen">
    <param name="profile" value="ultimaker2"/>
    <param name="printhead_urdf" value="$(find nonplanar_slicer)/urdf/ur5e_extruder_head.urdf"/>
    <param name="publish_bed_frame" value="false"/>
  </node>
  <node if="$(arg slice)" pkg="nonplanar_slicer" type="slice_once" name="slice_once" args="$(arg mesh)" output="screen"/>

  <group ns="arm">
    <param name="robot_description" textfile="$(find nonplanar_slicer)/urdf/ur5e_extruder.urdf"/>
    <node pkg="nonplanar_slicer" type="arm_trajectory" name="arm_trajectory" output="screen">
      <remap from="toolpath" to="/slicer_node/toolpath"/>
      <rosparam param="bed_pose" subst_value="true">$(arg bed_pose)</rosparam>
    </node>
    <node pkg="nonplanar_slicer" type="arm_follower" name="arm_follower" output="screen">
      <param name="speed" value="$(arg speed)"/>
      <rosparam param="bed_pose" subst_value="true">$(arg bed_pose)</rosparam>
    </node>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="publish_frequency" value="30"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find nonplanar_slicer)/rviz/arm.rviz"/>
</launch>
