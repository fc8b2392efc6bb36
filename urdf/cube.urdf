<?xml version="1.0"?>
<!-- A 5 cm cube; its colour comes from the task file.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="cube">
  <link name="cube">
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/><inertia ixx="2.5e-05" iyy="2.5e-05" izz="2.5e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.9"/></contact>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.05"/></geometry><material name="cube_m0"><color rgba="0.95 0.95 0.95 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
  </link>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="cube_to_grasp" type="fixed">
    <parent link="cube"/><child link="grasp"/>
    <origin xyz="0 0 0.047" rpy="0 0 0"/>
  </joint>
</robot>
