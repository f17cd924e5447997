<?xml version="1.0"?>
<!-- Test fixture: a 2-link arm moving in the vertical x-z plane, made-up numbers chosen for
     closed-form checks. Both joints turn about -y, so a positive angle raises the arm and
     q = 0 holds it horizontal. Link i: length l, centre of mass lc along x of its frame,
     inertia about the centre of mass (Iyy is the one about the joint axes).
     l1 = 0.5 m, lc1 = 0.2 m, m1 = 3 kg, Iyy1 = 0.05 kg m^2;
     tool0 at 0.3 m along link 2, lc2 = 0.15 m, m2 = 2 kg, Iyy2 = 0.02 kg m^2.
     Closed form (g = 9.81, gravity along -z):
       g1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2),  g2 = m2 lc2 g cos(q1 + q2)
       B11 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + armature1
       B12 = I2 + m2 (lc2^2 + l1 lc2 cos q2),  B22 = I2 + m2 lc2^2 + armature2 -->
<robot name="planar2">
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.0" upper="3.0" effort="100" velocity="3"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="6"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="tool0_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool0"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
