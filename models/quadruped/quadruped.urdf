<?xml version="1.0"?>
<!-- ERS-210-class quadruped (our own model). Kinematics from Tekkotsu ERS-210.kin /
     ERS210Info.h; masses, inertias and torque limits are estimates. See README.md.
     Frames: x forward, y left, z up. Legs: fl, fr (front), hl, hr (hind).
     Joint signs (same on both sides, so that a left/right mirror keeps every angle):
     rotator > 0 swings the leg forward; elevator > 0 abducts (foot outward);
     knee > 0 flexes (front: foot moves forward, elbow behind; hind: foot moves back). -->
<robot name="ers210_quadruped">
  <!-- visual colours; the shapes are drawn only (README.md: Visuals) -->
  <material name="shell"><color rgba="0.86 0.86 0.82 1"/></material>
  <material name="dark"><color rgba="0.22 0.22 0.25 1"/></material>
  <link name="body">
    <!-- trunk with head and battery: 1.02 kg box 0.20 x 0.11 x 0.08 m (estimate) -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.02"/>
      <inertia ixx="1.5725e-3" ixy="0" ixz="0" iyy="3.9440e-3" iyz="0" izz="4.4286e-3"/>
    </inertial>
    <visual name="trunk">
      <geometry><box size="0.2 0.11 0.08"/></geometry>
      <material name="shell"/>
    </visual>
    <visual name="head">
      <origin xyz="0.125 0 0.06"/>
      <geometry><box size="0.06 0.07 0.06"/></geometry>
      <material name="shell"/>
    </visual>
    <visual name="muzzle">
      <origin xyz="0.17 0 0.045"/>
      <geometry><box size="0.04 0.02 0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="fl_shoulder">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-6" ixy="0" ixz="0" iyy="1.8e-6" iyz="0" izz="1.8e-6"/>
    </inertial>
    <visual name="shoulder">
      <geometry><sphere radius="0.014"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="fl_upper">
    <inertial>
      <origin xyz="0 0.0045 -0.03475"/>
      <mass value="0.06"/>
      <inertia ixx="2.63e-5" ixy="0" ixz="0" iyy="2.63e-5" iyz="0" izz="4.3e-6"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0.0045 -0.0348" rpy="-0.1288 3.1416 0"/>
      <geometry><cylinder radius="0.014" length="0.0701"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="fl_lower">
    <inertial>
      <origin xyz="-0.002516 0 -0.032618"/>
      <mass value="0.035"/>
      <inertia ixx="1.35e-5" ixy="0" ixz="0" iyy="1.35e-5" iyz="0" izz="1.6e-6"/>
    </inertial>
    <visual name="shin">
      <origin xyz="-0.0025 0 -0.0326" rpy="0 -3.0646 0"/>
      <geometry><cylinder radius="0.011" length="0.0654"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="fl_foot">
    <!-- spherical paw, radius 13.96 mm; the contact point is its centre -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.9e-7" ixy="0" ixz="0" iyy="3.9e-7" iyz="0" izz="3.9e-7"/>
    </inertial>
    <visual name="paw">
      <geometry><sphere radius="0.0145"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="fl_rotator" type="revolute">
    <parent link="body"/>
    <child link="fl_shoulder"/>
    <origin xyz="0.0650 0.0625 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0420" upper="2.0420" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="fl_elevator" type="revolute">
    <parent link="fl_shoulder"/>
    <child link="fl_upper"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1920" upper="1.5533" effort="1.5" velocity="2.5"/>
  </joint>
  <joint name="fl_knee" type="revolute">
    <parent link="fl_upper"/>
    <child link="fl_lower"/>
    <origin xyz="0 0.0090 -0.0695"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4712" upper="2.5656" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="fl_foot_fixed" type="fixed">
    <parent link="fl_lower"/>
    <child link="fl_foot"/>
    <origin xyz="-0.005031 0 -0.065236"/>
  </joint>
  <link name="fr_shoulder">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-6" ixy="0" ixz="0" iyy="1.8e-6" iyz="0" izz="1.8e-6"/>
    </inertial>
    <visual name="shoulder">
      <geometry><sphere radius="0.014"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="fr_upper">
    <inertial>
      <origin xyz="0 -0.0045 -0.03475"/>
      <mass value="0.06"/>
      <inertia ixx="2.63e-5" ixy="0" ixz="0" iyy="2.63e-5" iyz="0" izz="4.3e-6"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 -0.0045 -0.0348" rpy="0.1288 3.1416 0"/>
      <geometry><cylinder radius="0.014" length="0.0701"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="fr_lower">
    <inertial>
      <origin xyz="-0.002516 0 -0.032618"/>
      <mass value="0.035"/>
      <inertia ixx="1.35e-5" ixy="0" ixz="0" iyy="1.35e-5" iyz="0" izz="1.6e-6"/>
    </inertial>
    <visual name="shin">
      <origin xyz="-0.0025 0 -0.0326" rpy="0 -3.0646 0"/>
      <geometry><cylinder radius="0.011" length="0.0654"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="fr_foot">
    <!-- spherical paw, radius 13.96 mm; the contact point is its centre -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.9e-7" ixy="0" ixz="0" iyy="3.9e-7" iyz="0" izz="3.9e-7"/>
    </inertial>
    <visual name="paw">
      <geometry><sphere radius="0.0145"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="fr_rotator" type="revolute">
    <parent link="body"/>
    <child link="fr_shoulder"/>
    <origin xyz="0.0650 -0.0625 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0420" upper="2.0420" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="fr_elevator" type="revolute">
    <parent link="fr_shoulder"/>
    <child link="fr_upper"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.1920" upper="1.5533" effort="1.5" velocity="2.5"/>
  </joint>
  <joint name="fr_knee" type="revolute">
    <parent link="fr_upper"/>
    <child link="fr_lower"/>
    <origin xyz="0 -0.0090 -0.0695"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4712" upper="2.5656" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="fr_foot_fixed" type="fixed">
    <parent link="fr_lower"/>
    <child link="fr_foot"/>
    <origin xyz="-0.005031 0 -0.065236"/>
  </joint>
  <link name="hl_shoulder">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-6" ixy="0" ixz="0" iyy="1.8e-6" iyz="0" izz="1.8e-6"/>
    </inertial>
    <visual name="shoulder">
      <geometry><sphere radius="0.014"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="hl_upper">
    <inertial>
      <origin xyz="0 0.0045 -0.03475"/>
      <mass value="0.06"/>
      <inertia ixx="2.63e-5" ixy="0" ixz="0" iyy="2.63e-5" iyz="0" izz="4.3e-6"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0.0045 -0.0348" rpy="-0.1288 3.1416 0"/>
      <geometry><cylinder radius="0.014" length="0.0701"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="hl_lower">
    <inertial>
      <origin xyz="0.006767 0 -0.033141"/>
      <mass value="0.035"/>
      <inertia ixx="1.35e-5" ixy="0" ixz="0" iyy="1.35e-5" iyz="0" izz="1.6e-6"/>
    </inertial>
    <visual name="shin">
      <origin xyz="0.0068 0 -0.0331" rpy="0 2.9402 0"/>
      <geometry><cylinder radius="0.011" length="0.0676"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="hl_foot">
    <!-- spherical paw, radius 13.96 mm; the contact point is its centre -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.9e-7" ixy="0" ixz="0" iyy="3.9e-7" iyz="0" izz="3.9e-7"/>
    </inertial>
    <visual name="paw">
      <geometry><sphere radius="0.0145"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="hl_rotator" type="revolute">
    <parent link="body"/>
    <child link="hl_shoulder"/>
    <origin xyz="-0.0650 0.0625 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0420" upper="2.0420" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="hl_elevator" type="revolute">
    <parent link="hl_shoulder"/>
    <child link="hl_upper"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1920" upper="1.5533" effort="1.5" velocity="2.5"/>
  </joint>
  <joint name="hl_knee" type="revolute">
    <parent link="hl_upper"/>
    <child link="hl_lower"/>
    <origin xyz="0 0.0090 -0.0695"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4712" upper="2.5656" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="hl_foot_fixed" type="fixed">
    <parent link="hl_lower"/>
    <child link="hl_foot"/>
    <origin xyz="0.013534 0 -0.066282"/>
  </joint>
  <link name="hr_shoulder">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-6" ixy="0" ixz="0" iyy="1.8e-6" iyz="0" izz="1.8e-6"/>
    </inertial>
    <visual name="shoulder">
      <geometry><sphere radius="0.014"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="hr_upper">
    <inertial>
      <origin xyz="0 -0.0045 -0.03475"/>
      <mass value="0.06"/>
      <inertia ixx="2.63e-5" ixy="0" ixz="0" iyy="2.63e-5" iyz="0" izz="4.3e-6"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 -0.0045 -0.0348" rpy="0.1288 3.1416 0"/>
      <geometry><cylinder radius="0.014" length="0.0701"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="hr_lower">
    <inertial>
      <origin xyz="0.006767 0 -0.033141"/>
      <mass value="0.035"/>
      <inertia ixx="1.35e-5" ixy="0" ixz="0" iyy="1.35e-5" iyz="0" izz="1.6e-6"/>
    </inertial>
    <visual name="shin">
      <origin xyz="0.0068 0 -0.0331" rpy="0 2.9402 0"/>
      <geometry><cylinder radius="0.011" length="0.0676"/></geometry>
      <material name="shell"/>
    </visual>
  </link>
  <link name="hr_foot">
    <!-- spherical paw, radius 13.96 mm; the contact point is its centre -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.9e-7" ixy="0" ixz="0" iyy="3.9e-7" iyz="0" izz="3.9e-7"/>
    </inertial>
    <visual name="paw">
      <geometry><sphere radius="0.0145"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="hr_rotator" type="revolute">
    <parent link="body"/>
    <child link="hr_shoulder"/>
    <origin xyz="-0.0650 -0.0625 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0420" upper="2.0420" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="hr_elevator" type="revolute">
    <parent link="hr_shoulder"/>
    <child link="hr_upper"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.1920" upper="1.5533" effort="1.5" velocity="2.5"/>
  </joint>
  <joint name="hr_knee" type="revolute">
    <parent link="hr_upper"/>
    <child link="hr_lower"/>
    <origin xyz="0 -0.0090 -0.0695"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4712" upper="2.5656" effort="1.5" velocity="2.8"/>
  </joint>
  <joint name="hr_foot_fixed" type="fixed">
    <parent link="hr_lower"/>
    <child link="hr_foot"/>
    <origin xyz="0.013534 0 -0.066282"/>
  </joint>
</robot>
