<?xml version="1.0"?>
<!-- Unitree A1-class quadruped (our own URDF text, numbers from Unitree's published A1 description;
     see README.md for every figure and its source). 12.453 kg.
     Frames: x forward, y left, z up; the trunk frame is the body centre between the four hip axes.
     Legs FL, FR, RL, RR. Every hip (abduction) axis is +x on ALL four legs (not mirrored): a
     positive hip angle moves the foot toward +y, i.e. outward on the left legs, inward on the right.
     Thigh and calf axes are +y on all legs: thigh > 0 swings the knee backward, calf < 0 flexes
     (its range is negative only); all knees point backward.
     <leg>_foot is the centre of the 0.02 m foot sphere (fixed joint <leg>_foot_fixed). -->
<robot name="a1_class_quadruped">
  <!-- visual colours; the shapes are drawn only (README.md: Visuals) -->
  <material name="body"><color rgba="0.32 0.33 0.36 1"/></material>
  <material name="dark"><color rgba="0.12 0.12 0.13 1"/></material>
  <material name="silver"><color rgba="0.70 0.71 0.74 1"/></material>
  <material name="foot"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="trunk">
    <!-- body with battery and electronics -->
    <inertial>
      <origin xyz="0.012731 0.002186 0.000515"/>
      <mass value="4.713"/>
      <inertia ixx="1.683993e-02" ixy="8.390200e-05" ixz="5.976790e-04" iyy="5.657903e-02" iyz="2.513400e-05" izz="6.471360e-02"/>
    </inertial>
    <visual name="trunk">
      <geometry><box size="0.267 0.194 0.114"/></geometry>
      <material name="body"/>
    </visual>
    <visual name="face">
      <origin xyz="0.14 0 0.01"/>
      <geometry><box size="0.02 0.12 0.05"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- FL leg (front left) -->
  <joint name="FL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <origin xyz="0.1805 0.047 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_hip">
    <!-- abduction motor housing; the thigh motor sits on its outer face -->
    <inertial>
      <origin xyz="-0.003311 0.000635 3.1e-05"/>
      <mass value="0.696"/>
      <inertia ixx="4.692460e-04" ixy="-9.409000e-06" ixz="-3.420000e-07" iyy="8.074900e-04" iyz="-4.660000e-07" izz="5.529290e-04"/>
    </inertial>
    <visual name="hip">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.0838 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="4.188790" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_thigh">
    <!-- thigh with the knee motor at its top, 0.2 m hip-to-knee -->
    <inertial>
      <origin xyz="-0.003237 -0.022327 -0.027326"/>
      <mass value="1.013"/>
      <inertia ixx="5.529065e-03" ixy="4.825000e-06" ixz="3.438690e-04" iyy="5.139339e-03" iyz="2.244800e-05" izz="1.367788e-03"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.034 0.0245 0.2"/></geometry>
      <material name="silver"/>
    </visual>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.696534" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_calf">
    <!-- calf rod, 0.2 m knee-to-foot-centre -->
    <inertial>
      <origin xyz="0.006435 0 -0.107388"/>
      <mass value="0.166"/>
      <inertia ixx="2.997972e-03" ixy="0.000000e+00" ixz="-1.411630e-04" iyy="3.014022e-03" iyz="0.000000e+00" izz="3.242600e-05"/>
    </inertial>
    <visual name="calf">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.016 0.016 0.2"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="FL_foot">
    <!-- rubber foot: 0.06 kg solid sphere r = 0.02 m, centred at the link origin -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.600000e-06" ixy="0.000000e+00" ixz="0.000000e+00" iyy="9.600000e-06" iyz="0.000000e+00" izz="9.600000e-06"/>
    </inertial>
    <visual name="foot">
      <geometry><sphere radius="0.022"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <!-- FR leg (front right) -->
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <origin xyz="0.1805 -0.047 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_hip">
    <!-- abduction motor housing; the thigh motor sits on its outer face -->
    <inertial>
      <origin xyz="-0.003311 -0.000635 3.1e-05"/>
      <mass value="0.696"/>
      <inertia ixx="4.692460e-04" ixy="9.409000e-06" ixz="-3.420000e-07" iyy="8.074900e-04" iyz="4.660000e-07" izz="5.529290e-04"/>
    </inertial>
    <visual name="hip">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.0838 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="4.188790" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_thigh">
    <!-- thigh with the knee motor at its top, 0.2 m hip-to-knee -->
    <inertial>
      <origin xyz="-0.003237 0.022327 -0.027326"/>
      <mass value="1.013"/>
      <inertia ixx="5.529065e-03" ixy="-4.825000e-06" ixz="3.438690e-04" iyy="5.139339e-03" iyz="-2.244800e-05" izz="1.367788e-03"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.034 0.0245 0.2"/></geometry>
      <material name="silver"/>
    </visual>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.696534" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_calf">
    <!-- calf rod, 0.2 m knee-to-foot-centre -->
    <inertial>
      <origin xyz="0.006435 0 -0.107388"/>
      <mass value="0.166"/>
      <inertia ixx="2.997972e-03" ixy="0.000000e+00" ixz="-1.411630e-04" iyy="3.014022e-03" iyz="0.000000e+00" izz="3.242600e-05"/>
    </inertial>
    <visual name="calf">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.016 0.016 0.2"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="FR_foot">
    <!-- rubber foot: 0.06 kg solid sphere r = 0.02 m, centred at the link origin -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.600000e-06" ixy="0.000000e+00" ixz="0.000000e+00" iyy="9.600000e-06" iyz="0.000000e+00" izz="9.600000e-06"/>
    </inertial>
    <visual name="foot">
      <geometry><sphere radius="0.022"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <!-- RL leg (rear left) -->
  <joint name="RL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <origin xyz="-0.1805 0.047 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_hip">
    <!-- abduction motor housing; the thigh motor sits on its outer face -->
    <inertial>
      <origin xyz="0.003311 0.000635 3.1e-05"/>
      <mass value="0.696"/>
      <inertia ixx="4.692460e-04" ixy="9.409000e-06" ixz="3.420000e-07" iyy="8.074900e-04" iyz="-4.660000e-07" izz="5.529290e-04"/>
    </inertial>
    <visual name="hip">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.0838 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="4.188790" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_thigh">
    <!-- thigh with the knee motor at its top, 0.2 m hip-to-knee -->
    <inertial>
      <origin xyz="-0.003237 -0.022327 -0.027326"/>
      <mass value="1.013"/>
      <inertia ixx="5.529065e-03" ixy="4.825000e-06" ixz="3.438690e-04" iyy="5.139339e-03" iyz="2.244800e-05" izz="1.367788e-03"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.034 0.0245 0.2"/></geometry>
      <material name="silver"/>
    </visual>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.696534" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_calf">
    <!-- calf rod, 0.2 m knee-to-foot-centre -->
    <inertial>
      <origin xyz="0.006435 0 -0.107388"/>
      <mass value="0.166"/>
      <inertia ixx="2.997972e-03" ixy="0.000000e+00" ixz="-1.411630e-04" iyy="3.014022e-03" iyz="0.000000e+00" izz="3.242600e-05"/>
    </inertial>
    <visual name="calf">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.016 0.016 0.2"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="RL_foot">
    <!-- rubber foot: 0.06 kg solid sphere r = 0.02 m, centred at the link origin -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.600000e-06" ixy="0.000000e+00" ixz="0.000000e+00" iyy="9.600000e-06" iyz="0.000000e+00" izz="9.600000e-06"/>
    </inertial>
    <visual name="foot">
      <geometry><sphere radius="0.022"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <!-- RR leg (rear right) -->
  <joint name="RR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <origin xyz="-0.1805 -0.047 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_hip">
    <!-- abduction motor housing; the thigh motor sits on its outer face -->
    <inertial>
      <origin xyz="0.003311 -0.000635 3.1e-05"/>
      <mass value="0.696"/>
      <inertia ixx="4.692460e-04" ixy="-9.409000e-06" ixz="3.420000e-07" iyy="8.074900e-04" iyz="4.660000e-07" izz="5.529290e-04"/>
    </inertial>
    <visual name="hip">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.0838 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="4.188790" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_thigh">
    <!-- thigh with the knee motor at its top, 0.2 m hip-to-knee -->
    <inertial>
      <origin xyz="-0.003237 0.022327 -0.027326"/>
      <mass value="1.013"/>
      <inertia ixx="5.529065e-03" ixy="-4.825000e-06" ixz="3.438690e-04" iyy="5.139339e-03" iyz="-2.244800e-05" izz="1.367788e-03"/>
    </inertial>
    <visual name="thigh">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.034 0.0245 0.2"/></geometry>
      <material name="silver"/>
    </visual>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.696534" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_calf">
    <!-- calf rod, 0.2 m knee-to-foot-centre -->
    <inertial>
      <origin xyz="0.006435 0 -0.107388"/>
      <mass value="0.166"/>
      <inertia ixx="2.997972e-03" ixy="0.000000e+00" ixz="-1.411630e-04" iyy="3.014022e-03" iyz="0.000000e+00" izz="3.242600e-05"/>
    </inertial>
    <visual name="calf">
      <origin xyz="0 0 -0.1"/>
      <geometry><box size="0.016 0.016 0.2"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="RR_foot">
    <!-- rubber foot: 0.06 kg solid sphere r = 0.02 m, centred at the link origin -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.600000e-06" ixy="0.000000e+00" ixz="0.000000e+00" iyy="9.600000e-06" iyz="0.000000e+00" izz="9.600000e-06"/>
    </inertial>
    <visual name="foot">
      <geometry><sphere radius="0.022"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
</robot>
