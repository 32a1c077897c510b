<?xml version="1.0"?>
<!-- Planar kicking leg: fixed pelvis, hip and knee hinges in the sagittal plane (x forward,
     z up). Segment data: de Leva (1996), male, H = 1.80 m, m = 75 kg; see README.md. -->
<robot name="kick_leg">
  <!-- visual colours; the shapes are drawn only (README.md: Visuals) -->
  <material name="pelvis"><color rgba="0.30 0.36 0.48 1"/></material>
  <material name="thigh"><color rgba="0.86 0.58 0.40 1"/></material>
  <material name="shank"><color rgba="0.80 0.52 0.36 1"/></material>
  <material name="shoe"><color rgba="0.20 0.20 0.22 1"/></material>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="11.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual name="pelvis">
      <origin xyz="0 0 0.07"/>
      <geometry><box size="0.16 0.26 0.14"/></geometry>
      <material name="pelvis"/>
    </visual>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.179"/>
      <mass value="10.62"/>
      <inertia ixx="0.219" ixy="0" ixz="0" iyy="0.219" iyz="0" izz="0.045"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.2182"/>
      <geometry><cylinder radius="0.075" length="0.4365"/></geometry>
      <material name="thigh"/>
    </visual>
  </link>
  <link name="shank">
    <!-- shank and foot as one rigid body, foot centre of mass taken at the ankle -->
    <inertial>
      <origin xyz="0 0 -0.260"/>
      <mass value="4.28"/>
      <inertia ixx="0.095" ixy="0" ixz="0" iyy="0.095" iyz="0" izz="0.010"/>
    </inertial>
    <visual name="shank">
      <origin xyz="0 0 -0.2245"/>
      <geometry><cylinder radius="0.05" length="0.449"/></geometry>
      <material name="shank"/>
    </visual>
  </link>
  <link name="ankle">
    <visual name="foot">
      <origin xyz="0.06 0 -0.035"/>
      <geometry><box size="0.25 0.09 0.07"/></geometry>
      <material name="shoe"/>
    </visual>
  </link>
  <!-- hip angle: flexion positive (thigh swings forward); axis −y makes +q move the knee to +x -->
  <joint name="hip" type="revolute">
    <parent link="pelvis"/>
    <child link="thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="2.1" effort="400" velocity="40"/>
  </joint>
  <!-- knee angle: flexion positive (shank folds back), 0 = straight leg -->
  <joint name="knee" type="revolute">
    <parent link="thigh"/>
    <child link="shank"/>
    <origin xyz="0 0 -0.4365"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.4" effort="400" velocity="40"/>
  </joint>
  <joint name="ankle_fixed" type="fixed">
    <parent link="shank"/>
    <child link="ankle"/>
    <origin xyz="0 0 -0.449"/>
  </joint>
</robot>
