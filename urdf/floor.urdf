<?xml version="1.0"?>
<!-- The room's floor, 6 x 6 m, its top at z = 0.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="floor">
  <link name="floor">
    <inertial><origin xyz="0 0 0"/><mass value="0"/><inertia ixx="1e-08" iyy="1e-08" izz="1e-08" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="0.9"/></contact>
    <visual><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><box size="6 6 0.02"/></geometry><material name="floor_m0"><color rgba="0.36 0.35 0.34 1"/></material></visual>
    <collision><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><box size="6 6 0.02"/></geometry></collision>
  </link>
</robot>
