<!--
  rviz demo: slicer.launch (slicer_node, the Ultimaker 2 URDF through robot_state_publisher, the
  head moving along the toolpath) + rviz with rviz/slicer.rviz, then one slice of
  models/quarter_sphere.stl so the latched toolpath markers show up.
    roslaunch nonplanar_slicer demo.launch [rviz:=false] [mesh:=/path/part.stl] [head_animation_speed:=10]
-->
<launch>
  <arg name="rviz" default="true"/>
  <arg name="mesh" default="$(find nonplanar_slicer)/models/quarter_sphere.stl"/>
  <arg name="slice" default="true" doc="slice $(arg mesh) once at start-up"/>
  <arg name="head_animation_speed" default="10" doc="head playback speed, multiple of the G-code feed rates"/>

  <include file="$(find nonplanar_slicer)/launch/slicer.launch">
    <arg name="head_animation_speed" value="$(arg head_animation_speed)"/>
  </include>

  <node if="$(arg slice)" pkg="nonplanar_slicer" type="slice_once" name="slice_once" args="$(arg mesh)" output="screen"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find nonplanar_slicer)/rviz/slicer.rviz"/>
</launch>
