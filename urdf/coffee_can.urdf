<?xml version="1.0"?>
<!-- Coffee can, 10 cm across, 12 cm tall, open, powder inside.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="coffee_can">
  <link name="coffee_can">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.4"/><inertia ixx="0.0008" iyy="0.0008" izz="0.0008" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.9"/></contact>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/coffee_can.obj" scale="1 1 1"/></geometry><material name="coffee_can_m0"><color rgba="0.12 0.36 0.22 1"/></material></visual>
    <collision><origin xyz="0.0485 0 0" rpy="0 0 0"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="0.0420022 0.02425 0" rpy="0 0 0.523599"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="0.02425 0.0420022 0" rpy="0 0 1.0472"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="2.96977e-18 0.0485 0" rpy="0 0 1.5708"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="-0.02425 0.0420022 0" rpy="0 0 2.0944"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="-0.0420022 0.02425 0" rpy="0 0 2.61799"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="-0.0485 5.93954e-18 0" rpy="0 0 3.14159"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="-0.0420022 -0.02425 0" rpy="0 0 3.66519"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="-0.02425 -0.0420022 0" rpy="0 0 4.18879"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="-8.90931e-18 -0.0485 0" rpy="0 0 4.71239"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="0.02425 -0.0420022 0" rpy="0 0 5.23599"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="0.0420022 -0.02425 0" rpy="0 0 5.75959"/><geometry><box size="0.003 0.0287949 0.12"/></geometry></collision>
    <collision><origin xyz="0 0 -0.057" rpy="0 0 0"/><geometry><box size="0.08 0.08 0.006"/></geometry></collision>
  </link>
  <link name="powder">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.0465" length="0.002"/></geometry><material name="powder_m0"><color rgba="0.3 0.18 0.09 1"/></material></visual>
  </link>
  <joint name="coffee_can_to_powder" type="fixed">
    <parent link="coffee_can"/><child link="powder"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="opening">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="coffee_can_to_opening" type="fixed">
    <parent link="coffee_can"/><child link="opening"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="coffee_can_to_grasp" type="fixed">
    <parent link="coffee_can"/><child link="grasp"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
</robot>
