<?xml version="1.0"?>
<!-- Water pot (jug) with a handle on -x and a spout on +x.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="pot">
  <link name="pot">
    <inertial><origin xyz="0 0 -0.02"/><mass value="0.9"/><inertia ixx="0.003" iyy="0.003" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.9"/></contact>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.15"/></geometry><material name="pot_m0"><color rgba="0.62 0.64 0.68 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.15"/></geometry></collision>
    <visual><origin xyz="0 0 0.079" rpy="0 0 0"/><geometry><cylinder radius="0.059" length="0.008"/></geometry><material name="pot_m1"><color rgba="0.35 0.36 0.4 1"/></material></visual>
    <collision><origin xyz="0 0 0.079" rpy="0 0 0"/><geometry><cylinder radius="0.059" length="0.008"/></geometry></collision>
    <visual><origin xyz="-0.1 0 0.005" rpy="0 0 0"/><geometry><box size="0.014 0.022 0.1"/></geometry><material name="pot_m2"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="-0.1 0 0.005" rpy="0 0 0"/><geometry><box size="0.014 0.022 0.1"/></geometry></collision>
    <visual><origin xyz="-0.0775 0 0.05" rpy="0 0 0"/><geometry><box size="0.05 0.018 0.014"/></geometry><material name="pot_m3"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="-0.0775 0 0.05" rpy="0 0 0"/><geometry><box size="0.05 0.018 0.014"/></geometry></collision>
    <visual><origin xyz="-0.0775 0 -0.04" rpy="0 0 0"/><geometry><box size="0.05 0.018 0.014"/></geometry><material name="pot_m4"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="-0.0775 0 -0.04" rpy="0 0 0"/><geometry><box size="0.05 0.018 0.014"/></geometry></collision>
    <visual><origin xyz="0.085 0 0.04" rpy="0 0.785398 0"/><geometry><cylinder radius="0.011" length="0.075"/></geometry><material name="pot_m5"><color rgba="0.62 0.64 0.68 1"/></material></visual>
    <collision><origin xyz="0.085 0 0.04" rpy="0 0.785398 0"/><geometry><cylinder radius="0.011" length="0.075"/></geometry></collision>
  </link>
  <link name="spout">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="pot_to_spout" type="fixed">
    <parent link="pot"/><child link="spout"/>
    <origin xyz="0.111 0 0.067" rpy="0 0 0"/>
  </joint>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="pot_to_grasp" type="fixed">
    <parent link="pot"/><child link="grasp"/>
    <origin xyz="-0.1 0 0.062" rpy="0 0 0"/>
  </joint>
</robot>
