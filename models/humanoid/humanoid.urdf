<?xml version="1.0"?>
<!-- Small humanoid of the Robotis OP3 class (our own model): about 0.5 m tall, 3.147 kg.
     Masses, geometry and servo limits after the OP3 numbers in reference/model-data.md;
     inertias of uniform boxes, rods and spheres (estimates). See README.md.
     Frames: x forward, y left, z up; the torso frame is at hip-yaw level, midway between hips.
     Legs l_ and r_: hip_yaw (z), hip_roll (x), hip_pitch (y), knee (y), ankle_pitch (y),
     ankle_roll (x). Signs are the same on both sides (a left/right mirror keeps every angle):
     hip_yaw > 0 toe out, hip_roll > 0 leg outward, hip_pitch > 0 thigh forward,
     knee > 0 flexes, ankle_pitch > 0 toe up, ankle_roll > 0 sole outer edge down.
     Head and arms are fixed links (merged into the torso body). -->
<robot name="op3_class_humanoid">
  <!-- visual colours; the shapes are drawn only (README.md: Visuals) -->
  <material name="torso"><color rgba="0.16 0.36 0.70 1"/></material>
  <material name="head"><color rgba="0.90 0.90 0.90 1"/></material>
  <material name="limb"><color rgba="0.62 0.64 0.68 1"/></material>
  <material name="dark"><color rgba="0.22 0.22 0.25 1"/></material>
  <material name="foot"><color rgba="0.35 0.35 0.38 1"/></material>
  <link name="torso">
    <!-- torso with servos and battery: 1.349 kg box 0.09 x 0.13 x 0.15 m -->
    <inertial>
      <origin xyz="0 0 0.08"/>
      <mass value="1.349"/>
      <inertia ixx="4.4292e-03" ixy="0" ixz="0" iyy="3.4399e-03" iyz="0" izz="2.8104e-03"/>
    </inertial>
    <visual name="torso">
      <origin xyz="0 0 0.08"/>
      <geometry><box size="0.09 0.13 0.15"/></geometry>
      <material name="torso"/>
    </visual>
  </link>
  <link name="head">
    <!-- head: 0.148 kg sphere r = 0.045 m -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.148"/>
      <inertia ixx="1.1990e-04" ixy="0" ixz="0" iyy="1.1990e-04" iyz="0" izz="1.1990e-04"/>
    </inertial>
    <visual name="head">
      <geometry><sphere radius="0.045"/></geometry>
      <material name="head"/>
    </visual>
    <visual name="visor">
      <origin xyz="0.042 0 0.005"/>
      <geometry><box size="0.01 0.05 0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="head_fixed" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.2"/>
  </joint>
  <link name="l_arm">
    <!-- arm (3 servos, held fixed): 0.231 kg rod 0.20 m hanging from the shoulder -->
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.231"/>
      <inertia ixx="7.7000e-04" ixy="0" ixz="0" iyy="7.7000e-04" iyz="0" izz="4.6000e-05"/>
    </inertial>
    <visual name="arm">
      <origin xyz="0 0 -0.1"/>
      <geometry><cylinder radius="0.02" length="0.2"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <joint name="l_arm_fixed" type="fixed">
    <parent link="torso"/>
    <child link="l_arm"/>
    <origin xyz="0 0.085 0.15"/>
  </joint>
  <link name="r_arm">
    <!-- arm (3 servos, held fixed): 0.231 kg rod 0.20 m hanging from the shoulder -->
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.231"/>
      <inertia ixx="7.7000e-04" ixy="0" ixz="0" iyy="7.7000e-04" iyz="0" izz="4.6000e-05"/>
    </inertial>
    <visual name="arm">
      <origin xyz="0 0 -0.1"/>
      <geometry><cylinder radius="0.02" length="0.2"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <joint name="r_arm_fixed" type="fixed">
    <parent link="torso"/>
    <child link="r_arm"/>
    <origin xyz="0 -0.085 0.15"/>
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.014"/>
      <mass value="0.03"/>
      <inertia ixx="5.0000e-06" ixy="0" ixz="0" iyy="5.0000e-06" iyz="0" izz="5.0000e-06"/>
    </inertial>
    <visual name="hip_yaw">
      <origin xyz="0 0 -0.0143"/>
      <geometry><box size="0.03 0.03 0.0285"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_hip_roll_link">
    <!-- hip roll + pitch servos (0.05 m cube) -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="7.5000e-05" ixy="0" ixz="0" iyy="7.5000e-05" iyz="0" izz="7.5000e-05"/>
    </inertial>
    <visual name="hip_roll">
      <geometry><box size="0.05 0.04 0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.055"/>
      <mass value="0.12"/>
      <inertia ixx="1.3700e-04" ixy="0" ixz="0" iyy="1.3700e-04" iyz="0" izz="3.2000e-05"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.055"/>
      <geometry><cylinder radius="0.023" length="0.11"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.055"/>
      <mass value="0.07"/>
      <inertia ixx="7.9917e-05" ixy="0" ixz="0" iyy="7.9917e-05" iyz="0" izz="1.8667e-05"/>
    </inertial>
    <visual name="shank">
      <origin xyz="0 0 -0.055"/>
      <geometry><cylinder radius="0.023" length="0.11"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <link name="l_ankle_pitch_link">
    <!-- ankle pitch + roll servos (0.05 m cube) -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="5.0000e-05" ixy="0" ixz="0" iyy="5.0000e-05" iyz="0" izz="5.0000e-05"/>
    </inertial>
    <visual name="ankle">
      <geometry><box size="0.04 0.04 0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_foot">
    <!-- foot plate 0.11 x 0.06 x 0.008 m -->
    <inertial>
      <origin xyz="0 0 -0.026"/>
      <mass value="0.074"/>
      <inertia ixx="2.2595e-05" ixy="0" ixz="0" iyy="7.5011e-05" iyz="0" izz="9.6817e-05"/>
    </inertial>
    <visual name="foot">
      <origin xyz="0 0 -0.0205"/>
      <geometry><box size="0.11 0.06 0.02"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <link name="l_sole">
    <!-- centre of the flat sole (bottom surface), 0.11 x 0.06 m; contact frame -->
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.035 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 -0.0285"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.6" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1.6" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.11"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_pitch_link"/>
    <origin xyz="0 0 -0.11"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1.2" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_pitch_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="l_sole_fixed" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.0305"/>
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.014"/>
      <mass value="0.03"/>
      <inertia ixx="5.0000e-06" ixy="0" ixz="0" iyy="5.0000e-06" iyz="0" izz="5.0000e-06"/>
    </inertial>
    <visual name="hip_yaw">
      <origin xyz="0 0 -0.0143"/>
      <geometry><box size="0.03 0.03 0.0285"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_hip_roll_link">
    <!-- hip roll + pitch servos (0.05 m cube) -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="7.5000e-05" ixy="0" ixz="0" iyy="7.5000e-05" iyz="0" izz="7.5000e-05"/>
    </inertial>
    <visual name="hip_roll">
      <geometry><box size="0.05 0.04 0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.055"/>
      <mass value="0.12"/>
      <inertia ixx="1.3700e-04" ixy="0" ixz="0" iyy="1.3700e-04" iyz="0" izz="3.2000e-05"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.055"/>
      <geometry><cylinder radius="0.023" length="0.11"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.055"/>
      <mass value="0.07"/>
      <inertia ixx="7.9917e-05" ixy="0" ixz="0" iyy="7.9917e-05" iyz="0" izz="1.8667e-05"/>
    </inertial>
    <visual name="shank">
      <origin xyz="0 0 -0.055"/>
      <geometry><cylinder radius="0.023" length="0.11"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <link name="r_ankle_pitch_link">
    <!-- ankle pitch + roll servos (0.05 m cube) -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="5.0000e-05" ixy="0" ixz="0" iyy="5.0000e-05" iyz="0" izz="5.0000e-05"/>
    </inertial>
    <visual name="ankle">
      <geometry><box size="0.04 0.04 0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_foot">
    <!-- foot plate 0.11 x 0.06 x 0.008 m -->
    <inertial>
      <origin xyz="0 0 -0.026"/>
      <mass value="0.074"/>
      <inertia ixx="2.2595e-05" ixy="0" ixz="0" iyy="7.5011e-05" iyz="0" izz="9.6817e-05"/>
    </inertial>
    <visual name="foot">
      <origin xyz="0 0 -0.0205"/>
      <geometry><box size="0.11 0.06 0.02"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <link name="r_sole">
    <!-- centre of the flat sole (bottom surface), 0.11 x 0.06 m; contact frame -->
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.035 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.6" upper="0.6" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 -0.0285"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="0.6" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1.6" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.11"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_pitch_link"/>
    <origin xyz="0 0 -0.11"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1.2" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_pitch_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="5.0" velocity="4.8"/>
  </joint>
  <joint name="r_sole_fixed" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.0305"/>
  </joint>
</robot>
