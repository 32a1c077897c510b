<?xml version="1.0"?>
<!-- Adult-size biped of the Unitree G1 class (our own URDF text; masses, inertias, geometry and
     joint limits from Unitree's published G1 description, see README.md). 32.105 kg, 1.32 m.
     Frames: x forward, y left, z up. Root link: pelvis (frame between the hip-pitch axes, 0.1027 m
     above them). Legs left_ / right_, in chain order hip_pitch (y), hip_roll (x), hip_yaw (z),
     knee (y), ankle_pitch (y), ankle_roll (x). The axes are the SAME vectors on both legs (not
     mirrored), so hip_roll, hip_yaw and ankle_roll change sign under a left/right mirror.
     The hip-roll frame is pitched by -0.1749 rad and the knee frame pitches back by +0.1749 rad,
     as in the maker's model: the hip-roll and hip-yaw axes are tilted, the shank is vertical.
     Torso, head and both arms are fixed links (merged into the pelvis body by a loader that
     merges fixed joints). <side>_sole: centre of the sole's bottom face, x forward, z up. -->
<robot name="g1_class_biped">
  <!-- visual colours; the shapes are drawn only (README.md: Visuals) -->
  <material name="shell"><color rgba="0.84 0.85 0.87 1"/></material>
  <material name="dark"><color rgba="0.18 0.18 0.20 1"/></material>
  <material name="foot"><color rgba="0.28 0.28 0.30 1"/></material>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 -0.07605"/>
      <mass value="3.813"/>
      <inertia ixx="1.054900e-02" ixy="0.000000e+00" ixz="2.100000e-06" iyy="9.308900e-03" iyz="0.000000e+00" izz="7.918400e-03"/>
    </inertial>
    <visual name="pelvis">
      <origin xyz="0 0 -0.07"/>
      <geometry><box size="0.12 0.22 0.12"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <joint name="waist_fixed" type="fixed">
    <!-- waist held straight; the torso frame sits on the waist axis, 0.044 m above the pelvis frame -->
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="-0.0039635 0 0.044"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0.000931 0.000346 0.15082"/>
      <mass value="6.78"/>
      <inertia ixx="5.905000e-02" ixy="3.330200e-05" ixz="-1.771500e-03" iyy="4.701400e-02" iyz="-2.239900e-05" izz="2.565200e-02"/>
    </inertial>
    <visual name="torso">
      <origin xyz="0 0 0.17"/>
      <geometry><box size="0.16 0.26 0.32"/></geometry>
      <material name="shell"/>
    </visual>
    <visual name="chest">
      <origin xyz="0.085 0 0.22"/>
      <geometry><box size="0.02 0.16 0.14"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="head_fixed" type="fixed">
    <!-- head frame at the head's centre of mass -->
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0.0092305 0.000299 0.405869"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.036"/>
      <inertia ixx="4.085051e-03" ixy="-2.543000e-06" ixz="-6.945500e-05" iyy="4.185212e-03" iyz="-3.726000e-06" izz="1.807911e-03"/>
    </inertial>
    <visual name="head">
      <geometry><box size="0.12 0.12 0.16"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="left_arm_fixed" type="fixed">
    <!-- arm hanging in the maker's zero pose, five bodies merged; frame at the shoulder-pitch axis, torso axes -->
    <parent link="torso"/>
    <child link="left_arm"/>
    <origin xyz="0.0039563 0.10022 0.24778"/>
  </joint>
  <link name="left_arm">
    <inertial>
      <origin xyz="0.0445839 0.0452867 -0.118438"/>
      <mass value="3.05193"/>
      <inertia ixx="2.256304e-02" ixy="-5.892205e-04" ixz="1.047180e-02" iyy="4.036173e-02" iyz="8.766740e-04" izz="1.949408e-02"/>
    </inertial>
    <visual name="arm">
      <origin xyz="0.0446 0.0453 -0.1184" rpy="-0.3437 2.7815 0"/>
      <geometry><cylinder radius="0.04" length="0.2689"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <joint name="right_arm_fixed" type="fixed">
    <!-- arm hanging in the maker's zero pose, five bodies merged; frame at the shoulder-pitch axis, torso axes -->
    <parent link="torso"/>
    <child link="right_arm"/>
    <origin xyz="0.0039563 -0.10022 0.24778"/>
  </joint>
  <link name="right_arm">
    <inertial>
      <origin xyz="0.0445839 -0.0452867 -0.118438"/>
      <mass value="3.05193"/>
      <inertia ixx="2.256304e-02" ixy="5.892205e-04" ixz="1.047180e-02" iyy="4.036173e-02" iyz="-8.766740e-04" izz="1.949408e-02"/>
    </inertial>
    <visual name="arm">
      <origin xyz="0.0446 -0.0453 -0.1184" rpy="0.3437 2.7815 0"/>
      <geometry><cylinder radius="0.04" length="0.2689"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <!-- left leg -->
  <joint name="left_hip_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="left_hip_pitch_link"/>
    <origin xyz="0 0.064452 -0.1027"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5307" upper="2.8798" effort="88" velocity="32"/>
  </joint>
  <link name="left_hip_pitch_link">
    <inertial>
      <origin xyz="0.002741 0.047791 -0.02606"/>
      <mass value="1.35"/>
      <inertia ixx="1.811000e-03" ixy="3.680000e-05" ixz="-3.440000e-05" iyy="1.419300e-03" iyz="1.710000e-04" izz="1.281200e-03"/>
    </inertial>
    <visual name="hip_pitch">
      <origin xyz="0 0.045 -0.02" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.045" length="0.07"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_pitch_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0.052 -0.030465" rpy="0 -0.1749 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="2.9671" effort="88" velocity="32"/>
  </joint>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0.029812 -0.001045 -0.087934"/>
      <mass value="1.52"/>
      <inertia ixx="2.377300e-03" ixy="-3.800000e-06" ixz="-3.908000e-04" iyy="2.412300e-03" iyz="1.840000e-05" izz="1.659500e-03"/>
    </inertial>
    <visual name="hip_roll">
      <origin xyz="0.0125 0 -0.0621" rpy="0 2.9428 0"/>
      <geometry><cylinder radius="0.045" length="0.1266"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh"/>
    <origin xyz="0.025001 0 -0.12412"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7576" upper="2.7576" effort="88" velocity="32"/>
  </joint>
  <link name="left_thigh">
    <inertial>
      <origin xyz="-0.057709 -0.010981 -0.15078"/>
      <mass value="1.702"/>
      <inertia ixx="5.777400e-03" ixy="-5.411000e-04" ixz="-2.394800e-03" iyy="7.612400e-03" iyz="-7.072000e-04" izz="3.149000e-03"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="-0.0391 0.0011 -0.0887" rpy="-0.0111 -2.7259 0"/>
      <geometry><cylinder radius="0.05" length="0.1939"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="-0.078273 0.0021489 -0.17734" rpy="0 0.1749 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087267" upper="2.8798" effort="139" velocity="20"/>
  </joint>
  <link name="left_shank">
    <inertial>
      <origin xyz="0.005457 0.003964 -0.12074"/>
      <mass value="1.932"/>
      <inertia ixx="1.132900e-02" ixy="4.820000e-05" ixz="-4.490000e-05" iyy="1.127700e-02" iyz="-7.146000e-04" izz="1.516800e-03"/>
    </inertial>
    <visual name="shank">
      <origin xyz="0 0 -0.15" rpy="0.0003 3.1416 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_ankle_link"/>
    <origin xyz="0 -9.4445e-05 -0.30001"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.87267" upper="0.5236" effort="35" velocity="30"/>
  </joint>
  <link name="left_ankle_link">
    <inertial>
      <origin xyz="-0.007269 0 0.011137"/>
      <mass value="0.074"/>
      <inertia ixx="8.400000e-06" ixy="0.000000e+00" ixz="-2.900000e-06" iyy="1.890000e-05" iyz="0.000000e+00" izz="1.260000e-05"/>
    </inertial>
    <visual name="ankle">
      <geometry><box size="0.03 0.04 0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.017558"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="35" velocity="30"/>
  </joint>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.026505 0 -0.016425"/>
      <mass value="0.608"/>
      <inertia ixx="2.231000e-04" ixy="2.000000e-07" ixz="8.910000e-05" iyy="1.616100e-03" iyz="-1.000000e-07" izz="1.666700e-03"/>
    </inertial>
    <visual name="foot">
      <origin xyz="0.035 0 -0.02"/>
      <geometry><box size="0.18 0.06 0.03"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <joint name="left_sole_fixed" type="fixed">
    <!-- centre of the 0.18 x 0.06 m sole on its bottom face -->
    <parent link="left_foot"/>
    <child link="left_sole"/>
    <origin xyz="0.035 0 -0.035"/>
  </joint>
  <link name="left_sole"/>
  <!-- right leg -->
  <joint name="right_hip_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="right_hip_pitch_link"/>
    <origin xyz="0 -0.064452 -0.1027"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5307" upper="2.8798" effort="88" velocity="32"/>
  </joint>
  <link name="right_hip_pitch_link">
    <inertial>
      <origin xyz="0.002741 -0.047791 -0.02606"/>
      <mass value="1.35"/>
      <inertia ixx="1.811000e-03" ixy="-3.680000e-05" ixz="-3.440000e-05" iyy="1.419300e-03" iyz="-1.710000e-04" izz="1.281200e-03"/>
    </inertial>
    <visual name="hip_pitch">
      <origin xyz="0 -0.045 -0.02" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.045" length="0.07"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_pitch_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 -0.052 -0.030465" rpy="0 -0.1749 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.9671" upper="0.5236" effort="88" velocity="32"/>
  </joint>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0.029812 0.001045 -0.087934"/>
      <mass value="1.52"/>
      <inertia ixx="2.377300e-03" ixy="3.800000e-06" ixz="-3.908000e-04" iyy="2.412300e-03" iyz="-1.840000e-05" izz="1.659500e-03"/>
    </inertial>
    <visual name="hip_roll">
      <origin xyz="0.0125 0 -0.0621" rpy="0 2.9428 0"/>
      <geometry><cylinder radius="0.045" length="0.1266"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh"/>
    <origin xyz="0.025001 0 -0.12412"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7576" upper="2.7576" effort="88" velocity="32"/>
  </joint>
  <link name="right_thigh">
    <inertial>
      <origin xyz="-0.057709 0.010981 -0.15078"/>
      <mass value="1.702"/>
      <inertia ixx="5.777400e-03" ixy="5.411000e-04" ixz="-2.394800e-03" iyy="7.612400e-03" iyz="7.072000e-04" izz="3.149000e-03"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="-0.0391 -0.0011 -0.0887" rpy="0.0111 -2.7259 0"/>
      <geometry><cylinder radius="0.05" length="0.1939"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="-0.078273 -0.0021489 -0.17734" rpy="0 0.1749 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087267" upper="2.8798" effort="139" velocity="20"/>
  </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="0.005457 -0.003964 -0.12074"/>
      <mass value="1.932"/>
      <inertia ixx="1.132900e-02" ixy="-4.820000e-05" ixz="-4.490000e-05" iyy="1.127700e-02" iyz="7.146000e-04" izz="1.516800e-03"/>
    </inertial>
    <visual name="shank">
      <origin xyz="0 0 -0.15" rpy="-0.0003 3.1416 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_ankle_link"/>
    <origin xyz="0 9.4445e-05 -0.30001"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.87267" upper="0.5236" effort="35" velocity="30"/>
  </joint>
  <link name="right_ankle_link">
    <inertial>
      <origin xyz="-0.007269 0 0.011137"/>
      <mass value="0.074"/>
      <inertia ixx="8.400000e-06" ixy="0.000000e+00" ixz="-2.900000e-06" iyy="1.890000e-05" iyz="0.000000e+00" izz="1.260000e-05"/>
    </inertial>
    <visual name="ankle">
      <geometry><box size="0.03 0.04 0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.017558"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="35" velocity="30"/>
  </joint>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.026505 0 -0.016425"/>
      <mass value="0.608"/>
      <inertia ixx="2.231000e-04" ixy="-2.000000e-07" ixz="8.910000e-05" iyy="1.616100e-03" iyz="1.000000e-07" izz="1.666700e-03"/>
    </inertial>
    <visual name="foot">
      <origin xyz="0.035 0 -0.02"/>
      <geometry><box size="0.18 0.06 0.03"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <joint name="right_sole_fixed" type="fixed">
    <!-- centre of the 0.18 x 0.06 m sole on its bottom face -->
    <parent link="right_foot"/>
    <child link="right_sole"/>
    <origin xyz="0.035 0 -0.035"/>
  </joint>
  <link name="right_sole"/>
</robot>
