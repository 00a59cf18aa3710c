<?xml version="1.0"?>
<!-- Ultimaker 2 for the head collision check: bed moving down in Z, head on crossed X/Y rods; metres, tip-relative heights. -->
<!--
  Frames: 'world' is fixed; 'print_bed' is the G-code origin (x, y on the glass, z = 0 on its
  surface). With all joints at 0 the nozzle tip touches the bed origin, so the joint values are
  the G-code coordinates in metres. Joint 'z' pushes the bed DOWN (axis -z): a larger G-code Z
  leaves the nozzle higher over the bed.
  Head heights above the nozzle tip (UM2 head, measured from photos and the Ultimaker CAD):
    nozzle cone   0 .. 3.5 mm  (0.3 mm at the tip, 45 degrees, 3.8 mm radius at the top)
    heater block  3.5 .. 7.5 mm, 12 x 12 mm
    head body     from 7.5 mm (why the thesis used "nozzle only: 45 degrees up to 7.5 mm"), 40 x 40 mm
    fan shroud    from 4 mm, on the +X side only, 6 .. 25 mm out from the nozzle axis, 30 mm wide
    cross rods    axes 35 mm above the tip, 6 mm diameter, 300 mm long (the whole bed)
  The rod along X moves with the head in Y only, the rod along Y with the head in X only
  (joint 'x_follow' mimics 'x'), as on the real crossed-rod gantry.
-->
<robot name="ultimaker2">
  <material name="aluminium"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="brass"><color rgba="0.8 0.65 0.2 1"/></material>
  <material name="white"><color rgba="0.95 0.95 0.95 1"/></material>
  <material name="steel"><color rgba="0.5 0.5 0.55 1"/></material>
  <material name="glass"><color rgba="0.6 0.8 0.9 0.6"/></material>

  <link name="world"/>

  <!-- The glass plate is drawn but has no collision geometry: the print stands on it. -->
  <link name="print_bed">
    <visual>
      <origin xyz="0.1115 0.1115 -0.002"/>
      <geometry><box size="0.223 0.223 0.004"/></geometry>
      <material name="glass"/>
    </visual>
  </link>
  <joint name="z" type="prismatic">
    <parent link="world"/>
    <child link="print_bed"/>
    <origin xyz="0 0 0.25"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.205" effort="100" velocity="0.04"/>
  </joint>

  <!-- Carries the rod along X; moves in Y. -->
  <link name="y_carriage">
    <visual>
      <origin xyz="0.1115 0 0.035" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.003" length="0.3"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.1115 0 0.035" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.003" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="y" type="prismatic">
    <parent link="world"/>
    <child link="y_carriage"/>
    <origin xyz="0 0 0.25"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.223" effort="100" velocity="0.3"/>
  </joint>

  <!-- Carries the rod along Y; moves in X together with the head. -->
  <link name="x_carriage">
    <visual>
      <origin xyz="0 0.1115 0.035" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.003" length="0.3"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0.1115 0.035" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.003" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="x_follow" type="prismatic">
    <parent link="world"/>
    <child link="x_carriage"/>
    <origin xyz="0 0 0.25"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.223" effort="100" velocity="0.3"/>
    <mimic joint="x" multiplier="1" offset="0"/>
  </joint>

  <!-- The head frame sits at the nozzle tip; every head part is placed relative to it. -->
  <link name="head">
    <visual>
      <origin xyz="0 0 0.03"/>
      <geometry><box size="0.04 0.04 0.045"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><box size="0.04 0.04 0.045"/></geometry>
    </collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="y_carriage"/>
    <child link="head"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.223" effort="100" velocity="0.3"/>
  </joint>

  <link name="nozzle">
    <visual>
      <geometry><mesh filename="package://nonplanar_slicer/urdf/meshes/ultimaker2_nozzle.stl"/></geometry>
      <material name="brass"/>
    </visual>
    <collision>
      <geometry><mesh filename="package://nonplanar_slicer/urdf/meshes/ultimaker2_nozzle.stl"/></geometry>
    </collision>
  </link>
  <joint name="head_to_nozzle" type="fixed">
    <parent link="head"/>
    <child link="nozzle"/>
  </joint>

  <link name="nozzle_tip"/>
  <joint name="nozzle_to_tip" type="fixed">
    <parent link="nozzle"/>
    <child link="nozzle_tip"/>
  </joint>

  <link name="heater_block">
    <visual>
      <origin xyz="0 0 0.0055"/>
      <geometry><box size="0.012 0.012 0.004"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0055"/>
      <geometry><box size="0.012 0.012 0.004"/></geometry>
    </collision>
  </link>
  <joint name="head_to_heater_block" type="fixed">
    <parent link="head"/>
    <child link="heater_block"/>
  </joint>

  <link name="fan_shroud">
    <visual>
      <origin xyz="0.0155 0 0.012"/>
      <geometry><box size="0.019 0.03 0.016"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.0155 0 0.012"/>
      <geometry><box size="0.019 0.03 0.016"/></geometry>
    </collision>
  </link>
  <joint name="head_to_fan_shroud" type="fixed">
    <parent link="head"/>
    <child link="fan_shroud"/>
  </joint>
</robot>
