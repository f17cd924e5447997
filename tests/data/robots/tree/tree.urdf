<?xml version="1.0"?>
<!-- Test fixture: not a serial chain, two arms hang from the base. -->
<robot name="tree">
  <link name="base_link"/>
  <joint name="left" type="revolute">
    <parent link="base_link"/>
    <child link="left_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="left_link">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="right" type="revolute">
    <parent link="base_link"/>
    <child link="right_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="right_link">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>
