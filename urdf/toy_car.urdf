<?xml version="1.0"?>
<!-- A 12 cm toy car on four free wheels: push it and it rolls.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="toy_car">
  <link name="chassis">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.6"/></contact>
    <visual><origin xyz="0 0 0.012" rpy="0 0 0"/><geometry><box size="0.12 0.055 0.022"/></geometry><material name="chassis_m0"><color rgba="0.55 0.2 0.7 1"/></material></visual>
    <collision><origin xyz="0 0 0.012" rpy="0 0 0"/><geometry><box size="0.12 0.055 0.022"/></geometry></collision>
    <visual><origin xyz="-0.01 0 0.033" rpy="0 0 0"/><geometry><box size="0.06 0.048 0.022"/></geometry><material name="chassis_m1"><color rgba="0.7 0.85 0.95 1"/></material></visual>
    <collision><origin xyz="-0.01 0 0.033" rpy="0 0 0"/><geometry><box size="0.06 0.048 0.022"/></geometry></collision>
  </link>
  <link name="wheel_front_left">
    <inertial><origin xyz="0 0 0"/><mass value="0.008"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1"/><rolling_friction value="0.0002"/><spinning_friction value="0.0002"/></contact>
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry><material name="wheel_front_left_m0"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry></collision>
  </link>
  <joint name="wheel_front_left_axle" type="continuous">
    <parent link="chassis"/><child link="wheel_front_left"/>
    <origin xyz="0.04 0.033 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_front_right">
    <inertial><origin xyz="0 0 0"/><mass value="0.008"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1"/><rolling_friction value="0.0002"/><spinning_friction value="0.0002"/></contact>
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry><material name="wheel_front_right_m0"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry></collision>
  </link>
  <joint name="wheel_front_right_axle" type="continuous">
    <parent link="chassis"/><child link="wheel_front_right"/>
    <origin xyz="0.04 -0.033 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_rear_left">
    <inertial><origin xyz="0 0 0"/><mass value="0.008"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1"/><rolling_friction value="0.0002"/><spinning_friction value="0.0002"/></contact>
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry><material name="wheel_rear_left_m0"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry></collision>
  </link>
  <joint name="wheel_rear_left_axle" type="continuous">
    <parent link="chassis"/><child link="wheel_rear_left"/>
    <origin xyz="-0.04 0.033 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_rear_right">
    <inertial><origin xyz="0 0 0"/><mass value="0.008"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1"/><rolling_friction value="0.0002"/><spinning_friction value="0.0002"/></contact>
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry><material name="wheel_rear_right_m0"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.017" length="0.012"/></geometry></collision>
  </link>
  <joint name="wheel_rear_right_axle" type="continuous">
    <parent link="chassis"/><child link="wheel_rear_right"/>
    <origin xyz="-0.04 -0.033 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="chassis_to_grasp" type="fixed">
    <parent link="chassis"/><child link="grasp"/>
    <origin xyz="0 0 0.064" rpy="0 0 0"/>
  </joint>
</robot>
