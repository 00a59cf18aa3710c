<?xml version="1.0"?>
<!-- The arm cell's tool as the slicer's printhead (printhead_urdf): the hotend and extruder of urdf/ur5e_extruder.urdf swept about the nozzle axis; metres. -->
<!--
  On the arm the tool stays vertical, but the IK turns it about its own axis to keep away from
  singularities and limits, so the slicer's fixed head must hold the tool at every turn: each
  shape here is the solid of revolution, about the nozzle axis, of a tool shape of the arm's
  URDF (heights above the nozzle tip; test/arm/tool_sweep_test.cpp checks the containment):
    nozzle        0 .. 15 mm,  radius 3.5 mm (coaxial)
    heater block  15 .. 30 mm, 20 x 16 mm, 2 mm off the axis -> radius 14.5 mm
    heat sink     30 .. 120 mm, radius 11.5 mm (coaxial)
    bracket       120 .. 150 mm, 100 x 50 mm, reaching 80 mm off the axis -> radius 84 mm
  Above the flange (150 mm) the arm's own links are checked by the arm cell (nps::find_arm_collision).
  The prismatic x, y, z joints only let the slicer place the tip; they are no machine.
-->
<robot name="ur5e_extruder_head">
  <link name="world"/>
  <link name="print_bed"/>
  <joint name="bed" type="fixed">
    <parent link="world"/><child link="print_bed"/>
  </joint>
  <link name="x_axis"/>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="x_axis"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="y_axis"/>
  <joint name="y" type="prismatic">
    <parent link="x_axis"/><child link="y_axis"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="tool">
    <collision><origin xyz="0 0 0.0075"/><geometry><cylinder radius="0.0035" length="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.0225"/><geometry><cylinder radius="0.0145" length="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.0115" length="0.09"/></geometry></collision>
    <collision><origin xyz="0 0 0.135"/><geometry><cylinder radius="0.084" length="0.03"/></geometry></collision>
  </link>
  <joint name="z" type="prismatic">
    <parent link="y_axis"/><child link="tool"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="nozzle_tip"/>
  <joint name="tool_to_tip" type="fixed">
    <parent link="tool"/><child link="nozzle_tip"/>
  </joint>
</robot>
