<?xml version="1.0"?>
<!-- Three links whose meshes are in a package that is not installed (as a robot whose
     description comes without its mesh package): the viewer reports them in one line. -->
<robot name="missing_meshes">
  <link name="base">
    <visual><geometry><mesh filename="package://absent_meshes/base.dae"/></geometry></visual>
    <inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="arm">
    <visual><geometry><mesh filename="package://absent_meshes/arm.dae"/></geometry></visual>
    <inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="arm"/><child link="hand"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="hand">
    <visual><geometry><mesh filename="package://absent_meshes/hand.dae"/></geometry></visual>
    <inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>
