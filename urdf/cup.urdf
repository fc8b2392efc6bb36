<?xml version="1.0"?>
<!-- Coffee cup, 8 cm across, 9 cm tall, open top; content disc inside.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="cup">
  <link name="cup">
    <inertial><origin xyz="0 0 -0.01"/><mass value="0.25"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.9"/></contact>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/cup.obj" scale="1 1 1"/></geometry><material name="cup_m0"><color rgba="0.95 0.95 0.95 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry></collision>
  </link>
  <link name="content">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.0355" length="0.002"/></geometry><material name="content_m0"><color rgba="0.95 0.95 0.95 1"/></material></visual>
  </link>
  <joint name="cup_to_content" type="fixed">
    <parent link="cup"/><child link="content"/>
    <origin xyz="0 0 0.012" rpy="0 0 0"/>
  </joint>
  <link name="opening">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="cup_to_opening" type="fixed">
    <parent link="cup"/><child link="opening"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="cup_to_grasp" type="fixed">
    <parent link="cup"/><child link="grasp"/>
    <origin xyz="0 0 0.063" rpy="0 0 0"/>
  </joint>
</robot>
