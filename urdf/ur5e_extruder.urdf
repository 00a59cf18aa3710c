<?xml version="1.0"?>
<!-- A 6-axis cobot with a filament extruder as its tool, for the arm cell (nps_arm_trajectory, arm_trajectory); metres, radians. -->
<!--
  Kinematics: Universal Robots UR5e, from UR's published table of standard Denavit-Hartenberg
  parameters ("DH parameters for calculations of kinematics and dynamics", universal-robots.com):
    joint  d (m)    a (m)    alpha (rad)
    1      0.1625   0        pi/2
    2      0        -0.425   0
    3      0        -0.3922  0
    4      0.1333   0        pi/2
    5      0.0997   0        -pi/2
    6      0.0996   0        0
  Each link's frame is DH frame i-1 turned by its joint about z, so joint i+1's origin is
  Tz(d_i) Tx(a_i) Rx(alpha_i) and the product of the joints is the DH product exactly (frame 6 =
  tool0, the flange). Joint names are those of UR's ROS driver. Limits: UR5e data sheet, +-360 deg
  and 180 deg/s on every joint, but the elbow is held to +-180 deg as UR's own description does
  (beyond that the arm folds into itself). Collision shapes are cylinders along the DH links (the
  tubes and joint housings of the real arm, radii from the data sheet's drawings, rounded up), not
  the vendor's meshes: the DH model puts the shoulder and elbow offsets on the joint axes.
  The tool: a bracket on the flange holds the hotend 60 mm off the flange axis, so a turn of the
  tool about its own axis moves the whole wrist (the IK uses that freedom against singularities
  and limits). 'nozzle_tip' is the point that prints; its z axis runs from the tip up the nozzle
  (the Toolpath message's tool axis). The print bed is no part of the arm: its pose in base_link
  is a parameter (bed_pose of nps_arm_trajectory and arm_trajectory).
-->
<robot name="ur5e_extruder">
  <material name="grey"><color rgba="0.7 0.7 0.72 1"/></material>
  <material name="blue"><color rgba="0.3 0.5 0.8 1"/></material>
  <material name="black"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="brass"><color rgba="0.8 0.65 0.2 1"/></material>

  <link name="base_link">
    <visual><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.075" length="0.09"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.075" length="0.09"/></geometry></collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="150"/>
  </joint>
  <link name="shoulder_link">
    <visual><origin xyz="0 0 0.13"/><geometry><cylinder radius="0.06" length="0.08"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.13"/><geometry><cylinder radius="0.06" length="0.08"/></geometry></collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.570796326794897 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="150"/>
  </joint>
  <link name="upper_arm_link">
    <visual><origin xyz="-0.2125 0 0" rpy="0 1.570796326794897 0"/><geometry><cylinder radius="0.054" length="0.425"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.2125 0 0" rpy="0 1.570796326794897 0"/><geometry><cylinder radius="0.054" length="0.425"/></geometry></collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="3.1416" effort="150"/>
  </joint>
  <link name="forearm_link">
    <visual><origin xyz="-0.1961 0 0" rpy="0 1.570796326794897 0"/><geometry><cylinder radius="0.04" length="0.3922"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.1961 0 0" rpy="0 1.570796326794897 0"/><geometry><cylinder radius="0.04" length="0.3922"/></geometry></collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="28"/>
  </joint>
  <link name="wrist_1_link">
    <visual><origin xyz="0 0 0.0667"/><geometry><cylinder radius="0.038" length="0.1333"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.0667"/><geometry><cylinder radius="0.038" length="0.1333"/></geometry></collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.570796326794897 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="28"/>
  </joint>
  <link name="wrist_2_link">
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.038" length="0.0997"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.038" length="0.0997"/></geometry></collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.570796326794897 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="28"/>
  </joint>
  <link name="wrist_3_link">
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.038" length="0.0996"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.038" length="0.0996"/></geometry></collision>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

  <!-- The bracket (flange up to 30 mm) and the hotend's heat sink (30 .. 120 mm from the flange),
       60 mm off the flange axis in +x. -->
  <joint name="extruder_mount" type="fixed">
    <parent link="tool0"/><child link="extruder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="extruder">
    <visual><origin xyz="0.03 0 0.015"/><geometry><box size="0.1 0.05 0.03"/></geometry><material name="black"/></visual>
    <visual><origin xyz="0.06 0 0.075"/><geometry><cylinder radius="0.0115" length="0.09"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.03 0 0.015"/><geometry><box size="0.1 0.05 0.03"/></geometry></collision>
    <collision><origin xyz="0.06 0 0.075"/><geometry><cylinder radius="0.0115" length="0.09"/></geometry></collision>
  </link>

  <!-- Heater block (120 .. 135 mm) and nozzle cone (135 .. 150 mm, the tip). -->
  <joint name="hotend_mount" type="fixed">
    <parent link="extruder"/><child link="hotend"/>
    <origin xyz="0.06 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="hotend">
    <visual><origin xyz="0.002 0 0.0075"/><geometry><box size="0.02 0.016 0.015"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 0 0.0225"/><geometry><cylinder radius="0.0035" length="0.015"/></geometry><material name="brass"/></visual>
    <collision><origin xyz="0.002 0 0.0075"/><geometry><box size="0.02 0.016 0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.0225"/><geometry><cylinder radius="0.0035" length="0.015"/></geometry></collision>
  </link>

  <joint name="nozzle_tip_joint" type="fixed">
    <parent link="hotend"/><child link="nozzle_tip"/>
    <origin xyz="0 0 0.03" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="nozzle_tip"/>
</robot>
