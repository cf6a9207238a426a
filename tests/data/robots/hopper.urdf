<?xml version="1.0"?>
<!--
  hopper: a free-flyer body on one prismatic leg (10 kg), the smallest robot that can jump,
  for fast tests of flight phases. Written by the mcmotion authors.
  SPDX-License-Identifier: MIT OR Apache-2.0
-->
<robot name="hopper">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0867" ixy="0" ixz="0" iyy="0.0867" iyz="0" izz="0.0533"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.3"/></geometry>
    </visual>
  </link>
  <joint name="leg" type="prismatic">
    <parent link="body"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.2" velocity="4" effort="600"/>
  </joint>
  <link name="foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.0041" ixy="0" ixz="0" iyy="0.0041" iyz="0" izz="0.0075"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.04"/></geometry>
    </visual>
  </link>
  <joint name="sole_joint" type="fixed">
    <parent link="foot"/>
    <child link="sole"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
  </joint>
  <link name="sole"/>
</robot>
