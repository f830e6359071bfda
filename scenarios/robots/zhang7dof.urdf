<?xml version="1.0"?>
<!-- Zhang, Aerospace 9(2):69, 2022, Section 5.2: the 7-DOF robot (capture.md §6).
     OUR RECONSTRUCTION: the paper gives the lengths (a = 0.6, b = c = 0.2, d = e = 1.0,
     f = g = 0.2, k = 0.6 m) and the masses, but the joint axes and the layout only in a figure.
     The layout below was found by searching axis and link directions against the ten IEM values
     of the paper's Table 6 (unique best fit, Table 6 within 1.4 %, rms 0.8 %); h = 0.2 m is not
     identifiable from the data and is not used. SSRMS-like: joints 3, 4, 5 parallel, joint 7 rolls.
     All link frames are parallel to the base frame at zero joint angles; the base frame is at
     the base CoM (1000 kg, inertia 500 E). Each link's CoM is at the middle of its segment
     (link 7: 0.3 m from joint 7, the segment runs 0.6 m to the end-effector point); inertias
     about the CoM are those of solid cylinders of radius 0.05 m along the segment (link 7 with
     L = 0.2 m, which gives the paper's Table 5 values): I_axial = m r^2 / 2,
     I_perp = m (3 r^2 + L^2) / 12. Joint limits +-180 deg (the paper states none); no effort
     limits (effort 0 = none). Generated from capture.md §6; the values are exact, not rounded. -->
<robot name="zhang7dof">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1000"/>
      <inertia ixx="500" ixy="0" ixz="0" iyy="500" iyz="0" izz="500"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 -0.6 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.00625" ixy="0" ixz="0" iyy="0.01979166667" iyz="0" izz="0.01979166667"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0.1 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.01979166667" ixy="0" ixz="0" iyy="0.00625" iyz="0" izz="0.01979166667"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.0125" ixy="0" ixz="0" iyy="0.8395833333" iyz="0" izz="0.8395833333"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.0125" ixy="0" ixz="0" iyy="0.8395833333" iyz="0" izz="0.8395833333"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0.1 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.01979166667" ixy="0" ixz="0" iyy="0.00625" iyz="0" izz="0.01979166667"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.00625" ixy="0" ixz="0" iyy="0.01979166667" iyz="0" izz="0.01979166667"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0 0.3 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.03166666667" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03166666667"/>
    </inertial>
  </link>
  <joint name="ee_joint" type="fixed">
    <parent link="link7"/>
    <child link="ee"/>
    <origin xyz="0 0.6 0" rpy="0 0 0"/>
  </joint>
  <link name="ee">
    <!-- massless end-effector frame at (2.4, 0.4, 0) m at q = 0; the tip sphere is the
         contact geometry the plant uses -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
