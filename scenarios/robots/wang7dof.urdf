<?xml version="1.0"?>
<!-- Wang, Luo, Yuan, Walter, Nonlinear Dyn 92:1023, 2018, Table 1 (detumble.md §5).
     Base link frame at the base CoM. Link i frame origin at joint i; all link frames parallel
     to the base at zero joint angles. CoM of link i at a_i, joint i+1 at a_i + b_i (link i
     frame); joint 1 at b_0 from the base CoM; end-effector at a_7 + b_7 of link 7.
     Axes J1 z, J2 x, J3 y, J4 x, J5 y, J6 x, J7 z. Limits +-170 deg; no effort limits. -->
<robot name="wang7dof">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="200"/>
      <inertia ixx="50" ixy="0" ixz="0" iyy="100" iyz="0" izz="100"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.9 0.084 -0.6" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.0 0.0 0.128" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.084 0.256" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.0 -0.7 0.084" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.8" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.8"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.0 -1.36 0.084" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.0 0.0 0.09" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0 -0.084 0.09" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.0 -0.5 0.084" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.7" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.7"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0 -0.96 0.084" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.0 0.0 0.09" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.084 0.09" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.0 0.0 0.084" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.0 -0.09 0.084" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="0" velocity="0"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.0 0.0 0.12" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.4" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <joint name="ee_joint" type="fixed">
    <parent link="link7"/>
    <child link="ee"/>
    <origin xyz="0.0 0.0 0.33" rpy="0 0 0"/>
  </joint>
  <link name="ee">
    <!-- massless end-effector frame; the tip sphere is the contact geometry the plant uses -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
