<?xml version="1.0"?>
<!-- Zhang, Aerospace 9(2):69, 2022, Section 5.1 (capture.md §5). Planar: all joint axes z.
     Base link frame at the base CoM; joint 1 at 0.6 m along base x; links are uniform solid
     cylinders of radius 0.05 m along their local x (lengths 1.4, 1.6, 0.5 m), CoM at
     mid-length, inertia about the CoM: I_axial = m r^2 / 2, I_perp = m (3 r^2 + L^2) / 12.
     The paper's Table 2 prints these rounded (0.01/0.82/0.82, 0.01/1.28/1.28, 0.00/0.09/0.09;
     link 3's 0.0858 printed 0.09): the exact cylinder values are what it computed with (with
     them all of Table 3 matches within 0.15 %; with the printed ones rows are 0.3-2 % high).
     Joint angles are relative. Limits +-180 deg (the paper states none). No effort limits
     (effort 0 = none). -->
<robot name="zhang3dof">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="500"/>
      <inertia ixx="200" ixy="0" ixz="0" iyy="200" iyz="0" izz="200"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.7 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.00625" ixy="0" ixz="0" iyy="0.8197916667" iyz="0" izz="0.8197916667"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.8 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="1.28375" iyz="0" izz="1.28375"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="1.6 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="0" velocity="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.08583333333" iyz="0" izz="0.08583333333"/>
    </inertial>
  </link>
  <joint name="ee_joint" type="fixed">
    <parent link="link3"/>
    <child link="ee"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee">
    <!-- massless end-effector frame; the tip sphere is the contact geometry the plant uses -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
