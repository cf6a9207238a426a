<?xml version="1.0"?>
<!-- A tiny 58 kg biped for the motion! macro tests: pelvis + torso, 3-joint legs, 2-joint arms. -->
<robot name="tiny_biped">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 -0.100" rpy="0 0 0"/>
      <mass value="14"/>
      <inertia ixx="0.04667" ixy="0" ixz="0" iyy="0.04667" iyz="0" izz="0.01167"/>
    </inertial>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 -0.200" rpy="0 0 0"/>
      <mass value="14"/>
      <inertia ixx="0.18667" ixy="0" ixz="0" iyy="0.18667" iyz="0" izz="0.04667"/>
    </inertial>
  </link>
  <joint name="torso_joint" type="fixed">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.200" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.08000" ixy="0" ixz="0" iyy="0.08000" iyz="0" izz="0.02000"/>
    </inertial>
  </link>
  <link name="l_shin">
    <inertial>
      <origin xyz="0 0 -0.200" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.05333" ixy="0" ixz="0" iyy="0.05333" iyz="0" izz="0.01333"/>
    </inertial>
  </link>
  <link name="l_foot">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00031" ixy="0" ixz="0" iyy="0.00031" iyz="0" izz="0.00008"/>
    </inertial>
  </link>
  <link name="l_sole"/>
  <joint name="hip_l" type="revolute">
    <parent link="pelvis"/>
    <child link="l_thigh"/>
    <origin xyz="0 0.1 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shin"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="l_shin"/>
    <child link="l_foot"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.200" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.08000" ixy="0" ixz="0" iyy="0.08000" iyz="0" izz="0.02000"/>
    </inertial>
  </link>
  <link name="r_shin">
    <inertial>
      <origin xyz="0 0 -0.200" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.05333" ixy="0" ixz="0" iyy="0.05333" iyz="0" izz="0.01333"/>
    </inertial>
  </link>
  <link name="r_foot">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00031" ixy="0" ixz="0" iyy="0.00031" iyz="0" izz="0.00008"/>
    </inertial>
  </link>
  <link name="r_sole"/>
  <joint name="hip_r" type="revolute">
    <parent link="pelvis"/>
    <child link="r_thigh"/>
    <origin xyz="0 -0.1 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shin"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="r_shin"/>
    <child link="r_foot"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.140" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01307" ixy="0" ixz="0" iyy="0.01307" iyz="0" izz="0.00327"/>
    </inertial>
  </link>
  <link name="l_forearm">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00781" ixy="0" ixz="0" iyy="0.00781" iyz="0" izz="0.00195"/>
    </inertial>
  </link>
  <link name="l_hand_tip"/>
  <joint name="shoulder_l" type="revolute">
    <parent link="torso"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0.2 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="elbow_l" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="l_hand_tip_joint" type="fixed">
    <parent link="l_forearm"/>
    <child link="l_hand_tip"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.140" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01307" ixy="0" ixz="0" iyy="0.01307" iyz="0" izz="0.00327"/>
    </inertial>
  </link>
  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00781" ixy="0" ixz="0" iyy="0.00781" iyz="0" izz="0.00195"/>
    </inertial>
  </link>
  <link name="r_hand_tip"/>
  <joint name="shoulder_r" type="revolute">
    <parent link="torso"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 -0.2 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="elbow_r" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="300" velocity="5"/>
  </joint>
  <joint name="r_hand_tip_joint" type="fixed">
    <parent link="r_forearm"/>
    <child link="r_hand_tip"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
</robot>
