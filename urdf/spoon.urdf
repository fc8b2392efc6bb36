<?xml version="1.0"?>
<!-- Tea spoon lying flat, bowl on +x.
     Written by tools/make_models.py; edit that and rerun. -->
<robot name="spoon">
  <link name="spoon">
    <inertial><origin xyz="0 0 0"/><mass value="0.04"/><inertia ixx="5e-05" iyy="5e-05" izz="5e-05" ixy="0" ixz="0" iyz="0"/></inertial>
    <contact><lateral_friction value="1"/></contact>
    <visual><origin xyz="-0.03 0 0.002" rpy="0 0 0"/><geometry><box size="0.13 0.012 0.004"/></geometry><material name="spoon_m0"><color rgba="0.62 0.64 0.68 1"/></material></visual>
    <collision><origin xyz="-0.03 0 0.002" rpy="0 0 0"/><geometry><box size="0.13 0.012 0.004"/></geometry></collision>
    <visual><origin xyz="0.045 0 0.003" rpy="0 0 0"/><geometry><cylinder radius="0.019" length="0.006"/></geometry><material name="spoon_m1"><color rgba="0.62 0.64 0.68 1"/></material></visual>
    <collision><origin xyz="0.045 0 0.003" rpy="0 0 0"/><geometry><cylinder radius="0.019" length="0.006"/></geometry></collision>
  </link>
  <link name="load">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.014" length="0.003"/></geometry><material name="load_m0"><color rgba="0.62 0.64 0.68 1"/></material></visual>
  </link>
  <joint name="spoon_to_load" type="fixed">
    <parent link="spoon"/><child link="load"/>
    <origin xyz="0.045 0 0.0065" rpy="0 0 0"/>
  </joint>
  <link name="bowl">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="spoon_to_bowl" type="fixed">
    <parent link="spoon"/><child link="bowl"/>
    <origin xyz="0.045 0 0.004" rpy="0 0 0"/>
  </joint>
  <link name="grasp">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" iyy="1e-09" izz="1e-09" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="spoon_to_grasp" type="fixed">
    <parent link="spoon"/><child link="grasp"/>
    <origin xyz="-0.06 0 0.035" rpy="0 0 0"/>
  </joint>
</robot>
