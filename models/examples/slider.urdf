<?xml version="1.0"?>
<!-- A point mass of 1 kg on a horizontal prismatic joint (a double integrator: q'' = u / 1 kg).
     Limits are wide here; the example scenarios set their own bounds (see README.md). -->
<robot name="slider">
  <link name="rail"/>
  <link name="cart">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="rail"/>
    <child link="cart"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="1" velocity="100"/>
  </joint>
</robot>
