<?xml version="1.0"?>
<!-- Zhang, Aerospace 9(2):69, 2022, Section 5.1 (capture.md §5). Planar: all joint axes z.
     Base link frame at the base CoM; joint 1 at 0.6 m along base x; links are uniform rods
     along their local x (lengths 1.4, 1.6, 0.5 m), CoM at mid-length, inertia about the CoM.
     Joint angles are relative. Link 3 Ixx: the paper prints 0.00 (two decimals); 0.001 is used
     so the inertia is positive definite (never excited: motion stays in the x-y plane).
     Limits +-180 deg (the paper states none). No effort limits (effort 0 = none). -->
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
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.82" iyz="0" izz="0.82"/>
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
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="1.28" iyz="0" izz="1.28"/>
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
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.09"/>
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
