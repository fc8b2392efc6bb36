<?xml version="1.0"?>
<!-- A 7 cm play ball.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="ball">
  <link name="ball">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="2.5e-05" iyy="2.5e-05" izz="2.5e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.8"/><rolling_friction value="0.002"/><spinning_friction value="0.002"/><restitution value="0.5"/></contact>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.035"/></geometry><material name="ball_m0"><color rgba="0.95 0.82 0.1 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.035"/></geometry></collision>
  </link>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="ball_to_grasp" type="fixed">
    <parent link="ball"/><child link="grasp"/>
    <origin xyz="0 0 0.057" rpy="0 0 0"/>
  </joint>
</robot>
