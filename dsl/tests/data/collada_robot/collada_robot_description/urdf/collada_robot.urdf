<?xml version="1.0"?>
<!-- A 2-joint arm whose visuals are Collada meshes (generated for the mcmotion tests): a cube
     written in centimetres (its <unit> applied by the reader) and a pyramid written as a
     <polylist>, both found through package:// and the URDF's own folders. -->
<robot name="collada_robot">
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual>
      <geometry><mesh filename="package://collada_robot_description/meshes/cube_cm.dae"/></geometry>
      <material name="steel"><color rgba="0.55 0.6 0.7 1"/></material>
    </visual>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 0.15"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
    <visual>
      <geometry><mesh filename="package://collada_robot_description/meshes/pyramid.dae" scale="1 1 2"/></geometry>
      <material name="orange"><color rgba="0.85 0.5 0.2 1"/></material>
    </visual>
  </link>
  <link name="tip">
    <inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual>
      <geometry><mesh filename="package://collada_robot_description/meshes/pyramid.dae"/></geometry>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="arm"/><child link="tip"/><origin xyz="0 0 0.6"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>
</robot>
