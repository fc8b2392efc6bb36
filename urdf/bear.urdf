<?xml version="1.0"?>
<!-- Teddy-bear robot: turning head, two arms (shoulder pitch/roll, elbow).
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="bear">
  <link name="torso">
    <inertial><origin xyz="0 0 0"/><mass value="2"/><inertia ixx="0.008" iyy="0.008" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.8"/></contact>
    <visual><origin xyz="0 0 0.1235" rpy="0 0 0"/><geometry><cylinder radius="0.0806" length="0.13"/></geometry><material name="torso_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 0.1235" rpy="0 0 0"/><geometry><cylinder radius="0.0806" length="0.13"/></geometry></collision>
    <visual><origin xyz="0 0 0.1885" rpy="0 0 0"/><geometry><sphere radius="0.0806"/></geometry><material name="torso_m1"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 0.1885" rpy="0 0 0"/><geometry><sphere radius="0.0806"/></geometry></collision>
    <visual><origin xyz="0 0 0.0715" rpy="0 0 0"/><geometry><sphere radius="0.0832"/></geometry><material name="torso_m2"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 0.0715" rpy="0 0 0"/><geometry><sphere radius="0.0832"/></geometry></collision>
    <visual><origin xyz="0.0585 0 0.1105" rpy="0 0 0"/><geometry><sphere radius="0.0455"/></geometry><material name="torso_m3"><color rgba="0.78 0.78 0.8 1"/></material></visual>
    <collision><origin xyz="0.0585 0 0.1105" rpy="0 0 0"/><geometry><sphere radius="0.0455"/></geometry></collision>
    <visual><origin xyz="0.0715 0.0585 0.039" rpy="0 0 0"/><geometry><sphere radius="0.0416"/></geometry><material name="torso_m4"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0.0715 0.0585 0.039" rpy="0 0 0"/><geometry><sphere radius="0.0416"/></geometry></collision>
    <visual><origin xyz="0.0715 -0.0585 0.039" rpy="0 0 0"/><geometry><sphere radius="0.0416"/></geometry><material name="torso_m5"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0.0715 -0.0585 0.039" rpy="0 0 0"/><geometry><sphere radius="0.0416"/></geometry></collision>
    <visual><origin xyz="0.0975 0.0585 0.0325" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry><material name="torso_m6"><color rgba="0.32 0.32 0.36 1"/></material></visual>
    <collision><origin xyz="0.0975 0.0585 0.0325" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry></collision>
    <visual><origin xyz="0.0975 -0.0585 0.0325" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry><material name="torso_m7"><color rgba="0.32 0.32 0.36 1"/></material></visual>
    <collision><origin xyz="0.0975 -0.0585 0.0325" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry></collision>
  </link>
  <link name="neck">
    <inertial><origin xyz="0 0 0"/><mass value="0.02"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="head_yaw" type="revolute">
    <parent link="torso"/><child link="neck"/>
    <origin xyz="0 0 0.2665" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="5" velocity="4"/>
  </joint>
  <link name="head">
    <inertial><origin xyz="0 0 0"/><mass value="0.25"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.065" rpy="0 0 0"/><geometry><sphere radius="0.0715"/></geometry><material name="head_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 0.065" rpy="0 0 0"/><geometry><sphere radius="0.0715"/></geometry></collision>
    <visual><origin xyz="0.0585 0 0.052" rpy="0 0 0"/><geometry><sphere radius="0.0312"/></geometry><material name="head_m1"><color rgba="0.78 0.78 0.8 1"/></material></visual>
    <collision><origin xyz="0.0585 0 0.052" rpy="0 0 0"/><geometry><sphere radius="0.0312"/></geometry></collision>
    <visual><origin xyz="0.0858 0 0.0611" rpy="0 0 0"/><geometry><sphere radius="0.0104"/></geometry><material name="head_m2"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <visual><origin xyz="0.0624 0.0312 0.0936" rpy="0 0 0"/><geometry><sphere radius="0.0104"/></geometry><material name="head_m3"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <visual><origin xyz="0.0624 -0.0312 0.0936" rpy="0 0 0"/><geometry><sphere radius="0.0104"/></geometry><material name="head_m4"><color rgba="0.05 0.05 0.05 1"/></material></visual>
    <visual><origin xyz="-0.0065 0.0546 0.1235" rpy="0 0 0"/><geometry><sphere radius="0.026"/></geometry><material name="head_m5"><color rgba="0.32 0.32 0.36 1"/></material></visual>
    <collision><origin xyz="-0.0065 0.0546 0.1235" rpy="0 0 0"/><geometry><sphere radius="0.026"/></geometry></collision>
    <visual><origin xyz="-0.0065 -0.0546 0.1235" rpy="0 0 0"/><geometry><sphere radius="0.026"/></geometry><material name="head_m6"><color rgba="0.32 0.32 0.36 1"/></material></visual>
    <collision><origin xyz="-0.0065 -0.0546 0.1235" rpy="0 0 0"/><geometry><sphere radius="0.026"/></geometry></collision>
  </link>
  <joint name="head_pitch" type="revolute">
    <parent link="neck"/><child link="head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.8" effort="5" velocity="4"/>
  </joint>
  <link name="left_shoulder">
    <inertial><origin xyz="0 0 0"/><mass value="0.03"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0312"/></geometry><material name="left_shoulder_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0312"/></geometry></collision>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/><child link="left_shoulder"/>
    <origin xyz="0 0.0936 0.195" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="3" effort="8" velocity="14"/>
  </joint>
  <link name="left_upper_arm">
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/><inertia ixx="3e-05" iyy="3e-05" izz="3e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.06175" rpy="0 0 0"/><geometry><capsule radius="0.0273" length="0.078"/></geometry><material name="left_upper_arm_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 -0.06175" rpy="0 0 0"/><geometry><capsule radius="0.0273" length="0.078"/></geometry></collision>
  </link>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder"/><child link="left_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.8" effort="8" velocity="14"/>
  </joint>
  <link name="left_forearm">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="3e-05" iyy="3e-05" izz="3e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.0585" rpy="0 0 0"/><geometry><capsule radius="0.0247" length="0.078"/></geometry><material name="left_forearm_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 -0.0585" rpy="0 0 0"/><geometry><capsule radius="0.0247" length="0.078"/></geometry></collision>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/><child link="left_forearm"/>
    <origin xyz="0 0 -0.1235" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.4" effort="6" velocity="14"/>
  </joint>
  <link name="left_paw">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry><material name="left_paw_m0"><color rgba="0.32 0.32 0.36 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry></collision>
  </link>
  <joint name="left_forearm_to_left_paw" type="fixed">
    <parent link="left_forearm"/><child link="left_paw"/>
    <origin xyz="0 0 -0.117" rpy="0 0 0"/>
  </joint>
  <link name="right_shoulder">
    <inertial><origin xyz="0 0 0"/><mass value="0.03"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0312"/></geometry><material name="right_shoulder_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0312"/></geometry></collision>
  </link>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/><child link="right_shoulder"/>
    <origin xyz="0 -0.0936 0.195" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="3" effort="8" velocity="14"/>
  </joint>
  <link name="right_upper_arm">
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/><inertia ixx="3e-05" iyy="3e-05" izz="3e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.06175" rpy="0 0 0"/><geometry><capsule radius="0.0273" length="0.078"/></geometry><material name="right_upper_arm_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 -0.06175" rpy="0 0 0"/><geometry><capsule radius="0.0273" length="0.078"/></geometry></collision>
  </link>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder"/><child link="right_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="1.8" effort="8" velocity="14"/>
  </joint>
  <link name="right_forearm">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="3e-05" iyy="3e-05" izz="3e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.0585" rpy="0 0 0"/><geometry><capsule radius="0.0247" length="0.078"/></geometry><material name="right_forearm_m0"><color rgba="0.58 0.58 0.62 1"/></material></visual>
    <collision><origin xyz="0 0 -0.0585" rpy="0 0 0"/><geometry><capsule radius="0.0247" length="0.078"/></geometry></collision>
  </link>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/><child link="right_forearm"/>
    <origin xyz="0 0 -0.1235" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.4" effort="6" velocity="14"/>
  </joint>
  <link name="right_paw">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry><material name="right_paw_m0"><color rgba="0.32 0.32 0.36 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0286"/></geometry></collision>
  </link>
  <joint name="right_forearm_to_right_paw" type="fixed">
    <parent link="right_forearm"/><child link="right_paw"/>
    <origin xyz="0 0 -0.117" rpy="0 0 0"/>
  </joint>
</robot>
