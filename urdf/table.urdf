<?xml version="1.0"?>
<!-- Table, 1.6 x 1.0 m top at 0.75 m; origin on the floor.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="table">
  <link name="table">
    <inertial><origin xyz="0 0 0"/><mass value="0"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.8"/></contact>
    <visual><origin xyz="0 0 0.73" rpy="0 0 0"/><geometry><box size="1.6 1 0.04"/></geometry><material name="table_m0"><color rgba="0.56 0.59 0.63 1"/></material></visual>
    <collision><origin xyz="0 0 0.73" rpy="0 0 0"/><geometry><box size="1.6 1 0.04"/></geometry></collision>
    <visual><origin xyz="-0.75 -0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="table_m1"><color rgba="0.3 0.3 0.32 1"/></material></visual>
    <collision><origin xyz="-0.75 -0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry></collision>
    <visual><origin xyz="-0.75 0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="table_m2"><color rgba="0.3 0.3 0.32 1"/></material></visual>
    <collision><origin xyz="-0.75 0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry></collision>
    <visual><origin xyz="0.75 -0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="table_m3"><color rgba="0.3 0.3 0.32 1"/></material></visual>
    <collision><origin xyz="0.75 -0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry></collision>
    <visual><origin xyz="0.75 0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="table_m4"><color rgba="0.3 0.3 0.32 1"/></material></visual>
    <collision><origin xyz="0.75 0.45 0.355" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.71"/></geometry></collision>
  </link>
  <link name="top">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="table_to_top" type="fixed">
    <parent link="table"/><child link="top"/>
    <origin xyz="0 0 0.75" rpy="0 0 0"/>
  </joint>
</robot>
