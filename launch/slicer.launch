<!-- Starts slicer_node, which serves /slice: rosservice call /slice "{mesh_path: /path/part.stl}" -->
<launch>
  <arg name="profile" default="ultimaker2" doc="printer profile: a name under config/printers/ or a path"/>
  <arg name="output_dir" default="/tmp/nonplanar_slicer" doc="G-code is written only below this folder"/>
  <arg name="return_gcode" default="false" doc="also return the G-code text in the reply"/>
  <arg name="frame_id" default="print_bed" doc="frame of the toolpath markers (world -> frame_id is published)"/>
  <node pkg="nonplanar_slicer" type="slicer_node" name="slicer_node" output="screen">
    <param name="profile" value="$(arg profile)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="return_gcode" value="$(arg return_gcode)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
</launch>
