<?xml version="1.0"?>
<!-- A bed-slinger (i3 style) with a slim E3D V6 hotend for the head collision check: bed in Y, gantry in Z, head in X; metres. -->
<!--
  Frames: 'world' is fixed; 'print_bed' is the G-code origin (z = 0 on the sheet). With all
  joints at 0 the nozzle tip touches the bed origin. The bed slides in -Y (joint 'y', axis -y),
  so a larger G-code Y puts the nozzle further back on the bed; the X gantry rises in Z.
  Head heights above the nozzle tip (E3D V6 drawings):
    nozzle cone   0 .. 3 mm (0.25 mm at the tip, 3.5 mm radius at the top)
    heater block  3 .. 14.5 mm, 20 x 16 mm, 2 mm towards +X (the cartridge side)
    heat break    14.5 .. 17 mm, 7 mm diameter
    heat sink     17 .. 43 mm, 22.3 mm diameter
    fan duct      ring around the nozzle, 10 .. 16 mm, 15 mm inside and 22 mm outside radius
    carriage      behind the hotend (+Y 14 .. 42 mm), from 12 mm up
    X rods        8 mm, axes 20 mm (the low gantry) and 65 mm above the tip, 28 mm behind it
-->
<robot name="e3d_slim">
  <material name="aluminium"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="brass"><color rgba="0.8 0.65 0.2 1"/></material>
  <material name="black"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>
  <material name="steel"><color rgba="0.5 0.5 0.55 1"/></material>
  <material name="sheet"><color rgba="0.2 0.2 0.2 0.8"/></material>

  <link name="world"/>

  <link name="print_bed">
    <visual>
      <origin xyz="0.125 0.105 -0.002"/>
      <geometry><box size="0.25 0.21 0.004"/></geometry>
      <material name="sheet"/>
    </visual>
  </link>
  <joint name="y" type="prismatic">
    <parent link="world"/>
    <child link="print_bed"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.21" effort="100" velocity="0.2"/>
  </joint>

  <link name="x_gantry">
    <visual>
      <origin xyz="0.125 0.028 0.02" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.004" length="0.34"/></geometry>
      <material name="steel"/>
    </visual>
    <visual>
      <origin xyz="0.125 0.028 0.065" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.004" length="0.34"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.125 0.028 0.02" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.004" length="0.34"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.125 0.028 0.065" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.004" length="0.34"/></geometry>
    </collision>
  </link>
  <joint name="z" type="prismatic">
    <parent link="world"/>
    <child link="x_gantry"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.21" effort="100" velocity="0.012"/>
  </joint>

  <!-- The carriage frame sits at the nozzle tip; the hotend parts are placed relative to it. -->
  <link name="x_carriage">
    <visual>
      <origin xyz="0 0.028 0.0435"/>
      <geometry><box size="0.044 0.028 0.063"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0.028 0.0435"/>
      <geometry><box size="0.044 0.028 0.063"/></geometry>
    </collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="x_gantry"/>
    <child link="x_carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.25" effort="100" velocity="0.2"/>
  </joint>

  <link name="heat_sink">
    <visual>
      <origin xyz="0 0 0.03"/>
      <geometry><cylinder radius="0.01115" length="0.026"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><cylinder radius="0.01115" length="0.026"/></geometry>
    </collision>
    <!-- The heat break between block and sink. -->
    <collision>
      <origin xyz="0 0 0.01575"/>
      <geometry><cylinder radius="0.0035" length="0.0025"/></geometry>
    </collision>
  </link>
  <joint name="carriage_to_heat_sink" type="fixed">
    <parent link="x_carriage"/>
    <child link="heat_sink"/>
  </joint>

  <link name="heater_block">
    <visual>
      <origin xyz="0.002 0 0.00875"/>
      <geometry><box size="0.02 0.016 0.0115"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0.002 0 0.00875"/>
      <geometry><box size="0.02 0.016 0.0115"/></geometry>
    </collision>
  </link>
  <joint name="heat_sink_to_heater_block" type="fixed">
    <parent link="heat_sink"/>
    <child link="heater_block"/>
  </joint>

  <link name="nozzle">
    <visual>
      <geometry><mesh filename="package://nonplanar_slicer/urdf/meshes/e3d_v6_nozzle.stl"/></geometry>
      <material name="brass"/>
    </visual>
    <collision>
      <geometry><mesh filename="package://nonplanar_slicer/urdf/meshes/e3d_v6_nozzle.stl"/></geometry>
    </collision>
  </link>
  <joint name="heater_block_to_nozzle" type="fixed">
    <parent link="heater_block"/>
    <child link="nozzle"/>
  </joint>

  <link name="nozzle_tip"/>
  <joint name="nozzle_to_tip" type="fixed">
    <parent link="nozzle"/>
    <child link="nozzle_tip"/>
  </joint>

  <link name="fan_duct">
    <visual>
      <origin xyz="0 0 0.01"/>
      <geometry><mesh filename="package://nonplanar_slicer/urdf/meshes/e3d_fan_duct_ring.stl"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.01"/>
      <geometry><mesh filename="package://nonplanar_slicer/urdf/meshes/e3d_fan_duct_ring.stl"/></geometry>
    </collision>
  </link>
  <joint name="carriage_to_fan_duct" type="fixed">
    <parent link="x_carriage"/>
    <child link="fan_duct"/>
  </joint>
</robot>
