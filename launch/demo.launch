<!--
  rviz demo: slicer_node + the Ultimaker 2 model + rviz (rviz/slicer.rviz), then one slice of
  models/quarter_sphere.stl so the latched toolpath markers show up.
    roslaunch nonplanar_slicer demo.launch [rviz:=false] [mesh:=/path/part.stl]

  tf conflict and how it is resolved: slicer_node publishes a static world -> print_bed (identity),
  while the URDF has its own world -> print_bed through the prismatic joint 'z' (the bed moves).
  Two parents for print_bed would break tf, and the C++ node must stay as it is. So the URDF is
  loaded with every link renamed "um2/<link>" (plain text substitution with sed, no xacro), which
  robot_state_publisher publishes as a separate tree rooted at um2/world. scripts/fixed_joint_states
  publishes fixed joint states (Debian has no joint_state_publisher installed by default) and a static
  print_bed -> um2/world chosen so that um2/print_bed coincides with print_bed: the printer is drawn
  around the part in the slicer's own frames, and nothing publishes print_bed twice.
-->
<launch>
  <arg name="rviz" default="true"/>
  <arg name="mesh" default="$(find nonplanar_slicer)/models/quarter_sphere.stl"/>
  <arg name="slice" default="true" doc="slice $(arg mesh) once at start-up"/>
  <arg name="head_x" default="0.0" doc="parked head position, G-code metres"/>
  <arg name="head_y" default="0.0"/>
  <arg name="bed_z" default="0.12" doc="bed lowered this far (joint z), so the head is clear of the part"/>

  <include file="$(find nonplanar_slicer)/launch/slicer.launch"/>

  <param name="robot_description"
         command="sed -e 's|link name=&quot;|link name=&quot;um2/|g' -e 's|link=&quot;|link=&quot;um2/|g' $(find nonplanar_slicer)/urdf/ultimaker2.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="10"/>
  </node>
  <node pkg="nonplanar_slicer" type="fixed_joint_states" name="fixed_joint_states">
    <param name="x" value="$(arg head_x)"/>
    <param name="y" value="$(arg head_y)"/>
    <param name="z" value="$(arg bed_z)"/>
    <param name="printer_root" value="um2/world"/>
    <param name="bed_frame" value="print_bed"/>
  </node>

  <node if="$(arg slice)" pkg="nonplanar_slicer" type="slice_once" name="slice_once" args="$(arg mesh)" output="screen"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find nonplanar_slicer)/rviz/slicer.rviz"/>
</launch>
