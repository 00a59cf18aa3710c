<!--
  Starts slicer_node, which serves /slice and /slice_action:
    rosservice call /slice "{mesh_path: /path/part.stl}"
  With printer:=true (the default) the printer's URDF is loaded as robot_description and published
  through robot_state_publisher: the URDF then owns world -> print_bed (its bed moves on joint z),
  the slicer checks the head of that same URDF, and it publishes joint states that move the head
  along each job's G-code (head_animation_speed times the G-code's feed rates; 0 parks it).
-->
<launch>
  <arg name="profile" default="ultimaker2" doc="printer profile: a name under config/printers/ or a path"/>
  <arg name="output_dir" default="/tmp/nonplanar_slicer" doc="G-code is written only below this folder"/>
  <arg name="return_gcode" default="false" doc="also return the G-code text in the reply"/>
  <arg name="frame_id" default="print_bed" doc="frame of the toolpath markers (the G-code origin)"/>
  <arg name="printer" default="true" doc="publish the printer URDF through robot_state_publisher"/>
  <arg name="printer_urdf" default="$(find nonplanar_slicer)/urdf/ultimaker2.urdf" doc="the printer's URDF"/>
  <arg name="head_animation_speed" default="10" doc="head playback speed, multiple of the G-code feed rates"/>

  <param if="$(arg printer)" name="robot_description" textfile="$(arg printer_urdf)"/>
  <node if="$(arg printer)" pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="30"/>
  </node>

  <node pkg="nonplanar_slicer" type="slicer_node" name="slicer_node" output="screen">
    <param name="profile" value="$(arg profile)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="return_gcode" value="$(arg return_gcode)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="use_robot_description" value="$(arg printer)"/>
    <param name="publish_bed_frame" value="$(eval not arg('printer'))"/>
    <param name="head_joint_states" value="$(arg printer)"/>
    <param name="head_animation_speed" value="$(arg head_animation_speed)"/>
  </node>
</launch>
