<?xml version="1.0"?>
<!-- A test robot drawn with mesh visuals, in a ROS package's layout (mesh_robot/urdf,
     mesh_robot/meshes): a binary STL by a relative name, an OBJ by a relative name with a scale,
     a COLLADA file by package://, on a link merged into its parent through a fixed joint. -->
<robot name="mesh_robot">
  <material name="red">
    <color rgba="0.9 0.1 0.1 1"/>
  </material>
  <link name="base">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="tetrahedron">
      <origin xyz="0 0 0.05"/>
      <geometry>
        <mesh filename="../meshes/tetrahedron.stl"/>
      </geometry>
      <material name="red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry>
        <sphere radius="0.07"/>
      </geometry>
    </collision>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
    <visual name="cube">
      <origin xyz="0.25 0 0" rpy="0 0 0.3"/>
      <geometry>
        <mesh filename="../meshes/cube.obj" scale="1.5 1 1"/>
      </geometry>
      <material name="green">
        <color rgba="0.1 0.8 0.1 1"/>
      </material>
    </visual>
  </link>
  <link name="tip">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual name="octahedron">
      <origin xyz="0 0 0.1"/>
      <geometry>
        <mesh filename="package://mesh_robot/meshes/octahedron.dae"/>
      </geometry>
      <material name="blue">
        <color rgba="0.1 0.2 0.9 1"/>
      </material>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="10"/>
  </joint>
  <joint name="tip_fixed" type="fixed">
    <parent link="arm"/>
    <child link="tip"/>
    <origin xyz="0.5 0 0"/>
  </joint>
</robot>
