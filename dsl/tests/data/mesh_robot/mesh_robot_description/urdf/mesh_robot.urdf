<?xml version="1.0"?>
<!-- A 4-joint arm whose visuals are all meshes (generated for the mcmotion tests):
     package:// found through the URDF's own folders (base, upper), package:// found only
     through an explicit search path (forearm, in ../../share/mesh_parts), a path relative to
     this file (hand, OBJ), and a mesh that does not exist (ghost: drawn as a rod). -->
<robot name="mesh_robot">
  <material name="steel"><color rgba="0.55 0.6 0.7 1"/></material>
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><mesh filename="package://mesh_robot_description/meshes/base.stl"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.2"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
    <visual>
      <geometry><mesh filename="package://mesh_robot_description/meshes/upper.stl" scale="0.05 0.05 0.4"/></geometry>
      <material name="orange"><color rgba="0.85 0.5 0.2 1"/></material>
    </visual>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0 0 0.15"/><mass value="0.6"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0005"/></inertial>
    <visual>
      <geometry><mesh filename="package://mesh_parts/forearm.stl"/></geometry>
      <material name="green"><color rgba="0.3 0.7 0.4 1"/></material>
    </visual>
  </link>
  <link name="hand">
    <inertial><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual>
      <geometry><mesh filename="../meshes/hand.obj"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="ghost">
    <inertial><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <visual>
      <geometry><mesh filename="package://mesh_robot_description/meshes/missing.stl"/></geometry>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="forearm"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="30" velocity="3"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="forearm"/><child link="hand"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <joint name="tip" type="revolute">
    <parent link="hand"/><child link="ghost"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="3"/>
  </joint>
</robot>
