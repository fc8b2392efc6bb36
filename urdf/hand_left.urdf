<?xml version="1.0"?>
<!-- Human left hand and forearm, skin-toned, 20 finger joints.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="hand_left">
  <link name="anchor">
    <inertial><origin xyz="0 0 0"/><mass value="0"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="drive_x">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="x" type="prismatic">
    <parent link="anchor"/><child link="drive_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="400" velocity="5"/>
  </joint>
  <link name="drive_y">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="y" type="prismatic">
    <parent link="drive_x"/><child link="drive_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="400" velocity="5"/>
  </joint>
  <link name="drive_z">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="z" type="prismatic">
    <parent link="drive_y"/><child link="drive_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.5" effort="400" velocity="5"/>
  </joint>
  <link name="drive_yaw">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="drive_z"/><child link="drive_yaw"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28319" upper="6.28319" effort="60" velocity="5"/>
  </joint>
  <link name="drive_pitch">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="pitch" type="revolute">
    <parent link="drive_yaw"/><child link="drive_pitch"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="60" velocity="5"/>
  </joint>
  <joint name="roll" type="revolute">
    <parent link="drive_pitch"/><child link="palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="60" velocity="5"/>
  </joint>
  <link name="palm">
    <inertial><origin xyz="0 0 0"/><mass value="0.35"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.082 0.026"/></geometry><material name="palm_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.09 0.082 0.026"/></geometry></collision>
    <visual><origin xyz="-0.012 -0.03 -0.001" rpy="0 0 0"/><geometry><box size="0.045 0.03 0.024"/></geometry><material name="palm_m1"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="-0.012 -0.03 -0.001" rpy="0 0 0"/><geometry><box size="0.045 0.03 0.024"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.03" length="0.26"/></geometry><material name="forearm_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
  </link>
  <joint name="palm_to_forearm" type="fixed">
    <parent link="palm"/><child link="forearm"/>
    <origin xyz="-0.165 0 0.002" rpy="0 0 0"/>
  </joint>
  <link name="index_knuckle">
    <inertial><origin xyz="0 0 0"/><mass value="0.002"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="index_abd" type="revolute">
    <parent link="palm"/><child link="index_knuckle"/>
    <origin xyz="0.045 -0.03 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.45" upper="0.45" effort="2" velocity="8"/>
  </joint>
  <link name="index_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.022 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0355"/></geometry><material name="index_proximal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.022 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0355"/></geometry></collision>
  </link>
  <joint name="index_mcp" type="revolute">
    <parent link="index_knuckle"/><child link="index_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="index_middle">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.013 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0175"/></geometry><material name="index_middle_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.013 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0175"/></geometry></collision>
  </link>
  <joint name="index_pip" type="revolute">
    <parent link="index_proximal"/><child link="index_middle"/>
    <origin xyz="0.044 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="index_distal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.01 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0115"/></geometry><material name="index_distal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.01 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0115"/></geometry></collision>
  </link>
  <joint name="index_dip" type="revolute">
    <parent link="index_middle"/><child link="index_distal"/>
    <origin xyz="0.026 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="index_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="index_distal_to_index_tip" type="fixed">
    <parent link="index_distal"/><child link="index_tip"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
  </joint>
  <link name="middle_knuckle">
    <inertial><origin xyz="0 0 0"/><mass value="0.002"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="middle_abd" type="revolute">
    <parent link="palm"/><child link="middle_knuckle"/>
    <origin xyz="0.045 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.45" upper="0.45" effort="2" velocity="8"/>
  </joint>
  <link name="middle_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.024 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0395"/></geometry><material name="middle_proximal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.024 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0395"/></geometry></collision>
  </link>
  <joint name="middle_mcp" type="revolute">
    <parent link="middle_knuckle"/><child link="middle_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="middle_middle">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.0145 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0205"/></geometry><material name="middle_middle_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.0145 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0205"/></geometry></collision>
  </link>
  <joint name="middle_pip" type="revolute">
    <parent link="middle_proximal"/><child link="middle_middle"/>
    <origin xyz="0.048 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="middle_distal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.0105 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0125"/></geometry><material name="middle_distal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.0105 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0125"/></geometry></collision>
  </link>
  <joint name="middle_dip" type="revolute">
    <parent link="middle_middle"/><child link="middle_distal"/>
    <origin xyz="0.029 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="middle_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="middle_distal_to_middle_tip" type="fixed">
    <parent link="middle_distal"/><child link="middle_tip"/>
    <origin xyz="0.021 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ring_knuckle">
    <inertial><origin xyz="0 0 0"/><mass value="0.002"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="ring_abd" type="revolute">
    <parent link="palm"/><child link="ring_knuckle"/>
    <origin xyz="0.045 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.45" upper="0.45" effort="2" velocity="8"/>
  </joint>
  <link name="ring_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.0225 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0365"/></geometry><material name="ring_proximal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.0225 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0365"/></geometry></collision>
  </link>
  <joint name="ring_mcp" type="revolute">
    <parent link="ring_knuckle"/><child link="ring_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="ring_middle">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.0135 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0185"/></geometry><material name="ring_middle_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.0135 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0185"/></geometry></collision>
  </link>
  <joint name="ring_pip" type="revolute">
    <parent link="ring_proximal"/><child link="ring_middle"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="ring_distal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.01 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0115"/></geometry><material name="ring_distal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.01 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0115"/></geometry></collision>
  </link>
  <joint name="ring_dip" type="revolute">
    <parent link="ring_middle"/><child link="ring_distal"/>
    <origin xyz="0.027 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="ring_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="ring_distal_to_ring_tip" type="fixed">
    <parent link="ring_distal"/><child link="ring_tip"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
  </joint>
  <link name="little_knuckle">
    <inertial><origin xyz="0 0 0"/><mass value="0.002"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="little_abd" type="revolute">
    <parent link="palm"/><child link="little_knuckle"/>
    <origin xyz="0.045 0.029 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.45" upper="0.45" effort="2" velocity="8"/>
  </joint>
  <link name="little_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.018 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0275"/></geometry><material name="little_proximal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.018 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0275"/></geometry></collision>
  </link>
  <joint name="little_mcp" type="revolute">
    <parent link="little_knuckle"/><child link="little_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="little_middle">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.0105 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0125"/></geometry><material name="little_middle_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.0105 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0125"/></geometry></collision>
  </link>
  <joint name="little_pip" type="revolute">
    <parent link="little_proximal"/><child link="little_middle"/>
    <origin xyz="0.036 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="little_distal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.009 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0095"/></geometry><material name="little_distal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.009 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0085" length="0.0095"/></geometry></collision>
  </link>
  <joint name="little_dip" type="revolute">
    <parent link="little_middle"/><child link="little_distal"/>
    <origin xyz="0.021 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.75" effort="4" velocity="8"/>
  </joint>
  <link name="little_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="little_distal_to_little_tip" type="fixed">
    <parent link="little_distal"/><child link="little_tip"/>
    <origin xyz="0.018 0 0" rpy="0 0 0"/>
  </joint>
  <link name="thumb_base">
    <inertial><origin xyz="0 0 0"/><mass value="0.005"/><inertia ixx="1e-07" iyy="1e-07" izz="1e-07" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="thumb_abd" type="revolute">
    <parent link="palm"/><child link="thumb_base"/>
    <origin xyz="-0.018 -0.041 -0.004" rpy="0 0 -0.75"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.3" upper="1.6" effort="4" velocity="8"/>
  </joint>
  <link name="thumb_metacarpal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.02 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0095" length="0.0315"/></geometry><material name="thumb_metacarpal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.02 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0095" length="0.0315"/></geometry></collision>
  </link>
  <joint name="thumb_cmc" type="revolute">
    <parent link="thumb_base"/><child link="thumb_metacarpal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="1.6" effort="4" velocity="8"/>
  </joint>
  <link name="thumb_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.016 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0095" length="0.0235"/></geometry><material name="thumb_proximal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.016 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0095" length="0.0235"/></geometry></collision>
  </link>
  <joint name="thumb_mcp" type="revolute">
    <parent link="thumb_metacarpal"/><child link="thumb_proximal"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.6" effort="4" velocity="8"/>
  </joint>
  <link name="thumb_distal">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1.2"/></contact>
    <visual><origin xyz="0.013 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0095" length="0.0175"/></geometry><material name="thumb_distal_m0"><color rgba="0.87 0.66 0.53 1"/></material></visual>
    <collision><origin xyz="0.013 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.0095" length="0.0175"/></geometry></collision>
  </link>
  <joint name="thumb_ip" type="revolute">
    <parent link="thumb_proximal"/><child link="thumb_distal"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.6" effort="4" velocity="8"/>
  </joint>
  <link name="thumb_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="thumb_distal_to_thumb_tip" type="fixed">
    <parent link="thumb_distal"/><child link="thumb_tip"/>
    <origin xyz="0.026 0 0" rpy="0 0 0"/>
  </joint>
</robot>
