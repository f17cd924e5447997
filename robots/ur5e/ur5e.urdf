<?xml version="1.0"?>
<!--
  Universal Robots UR5e, standard Denavit-Hartenberg model (nominal, uncalibrated kinematics).

  Sources
    [R] Universal Robots support article "Parameters for calculations of kinematics and dynamics"
        (e-Series): DH table, link masses, centres of mass in the DH link frames.
    [R] Universal_Robots_ROS2_Description (tag 2.4.5) config/ur5e/default_kinematics.yaml,
        physical_parameters.yaml, joint_limits.yaml (position range, speed and maximum torque;
        joint_limits.yaml cites the UR5e User Manual and UR's article "Max. joint torques").
    [R] inertia tensors about the centre of mass: measured values from Universal_Robots_ROS2_Description
        pull request #256 (2025, "Update inertia matrix for UR3e and UR5e from measurements").
  Labels: [R] read from the named file, [S] second-hand, [D] derived, [A] assumed.

  Frames
    base_link is DH frame 0, i.e. UR's controller "Base" frame (z up along joint 1). Note that the
    ROS description's base_link is this frame rotated by pi about z (REP-103 x forward); here it is
    not. Joint <name> rotates about z of DH frame i-1 (Rz(theta_i), identity origin), child link
    link<i>_rot; the fixed joint link<i>_dh applies Tz(d_i) Tx(a_i) Rx(alpha_i), so link<i> is DH
    frame i: frame_i = frame_(i-1) Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i). No joint offsets, so
    q = 0 is UR's zero position (arm stretched out horizontally along -x of the base).
    tool0 coincides with DH frame 6, UR's tool flange frame.

  Inertials
    The ROS description's link frames are not the DH frames: shoulder_link = DH1 Rx(-pi/2),
    upper_arm_link = DH2 Tx(0.425), forearm_link = DH3 Tx(0.3922), wrist_1_link = DH4 Rx(-pi/2),
    wrist_2_link = DH5 Rx(pi/2), wrist_3_link = DH6 [D] (from default_kinematics.yaml). Its
    inertial origin rpy (pi/2,0,0) for shoulder and wrist_1 and (-pi/2,0,0) for wrist_2 rotates each
    of these frames back onto the DH axes, so the PR #256 tensors are expressed in the DH link
    frame axes [D]. They are therefore written here unchanged, with rpy = 0, at the DH centres of
    mass of the UR article. Check: mapping the ROS description's centres of mass (e.g. shoulder
    (0, -0.00193, -0.02561) m in shoulder_link, physical_parameters.yaml [R]) through these transforms reproduces the article's
    DH values exactly, and the world-frame inertia of every link agrees with the ROS description
    at random configurations (checked numerically with pinocchio).
-->
<robot name="ur5e">
  <!-- DH frame 0 (UR Base frame) -->
  <link name="base_link"/>

  <!-- ===== Joint 1: shoulder_pan_joint =====
       DH row 1: d1 = 0.1625 m [R], a1 = 0 m [R], alpha1 = pi/2 rad [R], theta1 = q1 (no offset) [R]; UR DH article / default_kinematics.yaml
       limits -360 .. 360 deg [R] (joint_limits.yaml, UR5e User Manual), written in rad [D]
       velocity = pi rad/s [D] = 180 deg/s [R] (joint_limits.yaml max_velocity, UR5e User Manual)
       effort = 150 N m [R] maximum (peak) joint torque (joint_limits.yaml max_effort, UR article 'Max. joint torques') -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="link1_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <link name="link1_rot"/>
  <joint name="link1_dh" type="fixed">
    <parent link="link1_rot"/>
    <child link="link1"/>
    <!-- Tz(d1) Tx(a1) Rx(alpha1): xyz = (a1, 0, d1), rpy = (alpha1, 0, 0) -->
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 1 (shoulder). m1 = 3.761 kg [R] (UR DH article, physical_parameters.yaml);
       COM = (0 -0.02561 0.00193) m in DH frame 1 [R] (UR DH article);
       inertia about the COM in DH frame 1 axes, kg m^2 [R] (PR #256 measured values): ixx 0.0070021, iyy 0.00648091, izz 0.00657286, ixy 7.3e-07, ixz -1.053e-05, iyz 0.00049994;
       PR #256 gives it with inertial rpy (pi/2, 0, 0) on the ROS shoulder_link, which equals the DH frame 1 axes [D] -->
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.02561 0.00193" rpy="0 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.0070021" ixy="7.3e-07" ixz="-1.053e-05" iyy="0.00648091" iyz="0.00049994" izz="0.00657286"/>
    </inertial>
  </link>

  <!-- ===== Joint 2: shoulder_lift_joint =====
       DH row 2: d2 = 0 m [R], a2 = -0.425 m [R], alpha2 = 0 rad [R], theta2 = q2 (no offset) [R]; UR DH article / default_kinematics.yaml
       limits -360 .. 360 deg [R] (joint_limits.yaml, UR5e User Manual), written in rad [D]
       velocity = pi rad/s [D] = 180 deg/s [R] (joint_limits.yaml max_velocity, UR5e User Manual)
       effort = 150 N m [R] maximum (peak) joint torque (joint_limits.yaml max_effort, UR article 'Max. joint torques') -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="link1"/>
    <child link="link2_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <link name="link2_rot"/>
  <joint name="link2_dh" type="fixed">
    <parent link="link2_rot"/>
    <child link="link2"/>
    <!-- Tz(d2) Tx(a2) Rx(alpha2): xyz = (a2, 0, d2), rpy = (alpha2, 0, 0) -->
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 2 (upper_arm). m2 = 8.058 kg [R] (UR DH article, physical_parameters.yaml);
       COM = (0.2125 0 0.11336) m in DH frame 2 [R] (UR DH article);
       inertia about the COM in DH frame 2 axes, kg m^2 [R] (PR #256 measured values): ixx 0.01505885, iyy 0.33388086, izz 0.33247207, ixy -5.4e-05, ixz 5.63e-06, iyz -1.81e-06;
       PR #256 gives it with rpy 0 on the ROS upper_arm_link, whose axes are parallel to DH frame 2 [D] -->
  <link name="link2">
    <inertial>
      <origin xyz="0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.01505885" ixy="-5.4e-05" ixz="5.63e-06" iyy="0.33388086" iyz="-1.81e-06" izz="0.33247207"/>
    </inertial>
  </link>

  <!-- ===== Joint 3: elbow_joint =====
       DH row 3: d3 = 0 m [R], a3 = -0.3922 m [R], alpha3 = 0 rad [R], theta3 = q3 (no offset) [R]; UR DH article / default_kinematics.yaml
       limits -360 .. 360 deg [R] (joint_limits.yaml, UR5e User Manual), written in rad [D]
       (the ROS description artificially narrows elbow_joint to +/-180 deg for planning; the hardware range
       is +/-360 deg, kept here)
       velocity = pi rad/s [D] = 180 deg/s [R] (joint_limits.yaml max_velocity, UR5e User Manual)
       effort = 150 N m [R] maximum (peak) joint torque (joint_limits.yaml max_effort, UR article 'Max. joint torques') -->
  <joint name="elbow_joint" type="revolute">
    <parent link="link2"/>
    <child link="link3_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <link name="link3_rot"/>
  <joint name="link3_dh" type="fixed">
    <parent link="link3_rot"/>
    <child link="link3"/>
    <!-- Tz(d3) Tx(a3) Rx(alpha3): xyz = (a3, 0, d3), rpy = (alpha3, 0, 0) -->
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 3 (forearm). m3 = 2.846 kg [R] (UR DH article, physical_parameters.yaml);
       COM = (0.15 0 0.0265) m in DH frame 3 [R] (UR DH article);
       inertia about the COM in DH frame 3 axes, kg m^2 [R] (PR #256 measured values): ixx 0.00399632, iyy 0.07879254, izz 0.0784851, ixy -1.365e-05, ixz 0.00137272, iyz -6.6e-06;
       PR #256 gives it with rpy 0 on the ROS forearm_link, whose axes are parallel to DH frame 3 [D] -->
  <link name="link3">
    <inertial>
      <origin xyz="0.15 0 0.0265" rpy="0 0 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.00399632" ixy="-1.365e-05" ixz="0.00137272" iyy="0.07879254" iyz="-6.6e-06" izz="0.0784851"/>
    </inertial>
  </link>

  <!-- ===== Joint 4: wrist_1_joint =====
       DH row 4: d4 = 0.1333 m [R], a4 = 0 m [R], alpha4 = pi/2 rad [R], theta4 = q4 (no offset) [R]; UR DH article / default_kinematics.yaml
       limits -360 .. 360 deg [R] (joint_limits.yaml, UR5e User Manual), written in rad [D]
       velocity = pi rad/s [D] = 180 deg/s [R] (joint_limits.yaml max_velocity, UR5e User Manual)
       effort = 28 N m [R] maximum (peak) joint torque (joint_limits.yaml max_effort, UR article 'Max. joint torques') -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="link3"/>
    <child link="link4_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <link name="link4_rot"/>
  <joint name="link4_dh" type="fixed">
    <parent link="link4_rot"/>
    <child link="link4"/>
    <!-- Tz(d4) Tx(a4) Rx(alpha4): xyz = (a4, 0, d4), rpy = (alpha4, 0, 0) -->
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 4 (wrist_1). m4 = 1.37 kg [R] (UR DH article, physical_parameters.yaml);
       COM = (0 -0.0018 0.01634) m in DH frame 4 [R] (UR DH article);
       inertia about the COM in DH frame 4 axes, kg m^2 [R] (PR #256 measured values): ixx 0.00165491, iyy 0.00135962, izz 0.00126279, ixy -2.82e-06, ixz -4.38e-06, iyz 0.00010157;
       PR #256 gives it with inertial rpy (pi/2, 0, 0) on the ROS wrist_1_link, which equals the DH frame 4 axes [D] -->
  <link name="link4">
    <inertial>
      <origin xyz="0 -0.0018 0.01634" rpy="0 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.00165491" ixy="-2.82e-06" ixz="-4.38e-06" iyy="0.00135962" iyz="0.00010157" izz="0.00126279"/>
    </inertial>
  </link>

  <!-- ===== Joint 5: wrist_2_joint =====
       DH row 5: d5 = 0.0997 m [R], a5 = 0 m [R], alpha5 = -pi/2 rad [R], theta5 = q5 (no offset) [R]; UR DH article / default_kinematics.yaml
       limits -360 .. 360 deg [R] (joint_limits.yaml, UR5e User Manual), written in rad [D]
       velocity = pi rad/s [D] = 180 deg/s [R] (joint_limits.yaml max_velocity, UR5e User Manual)
       effort = 28 N m [R] maximum (peak) joint torque (joint_limits.yaml max_effort, UR article 'Max. joint torques') -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="link4"/>
    <child link="link5_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <link name="link5_rot"/>
  <joint name="link5_dh" type="fixed">
    <parent link="link5_rot"/>
    <child link="link5"/>
    <!-- Tz(d5) Tx(a5) Rx(alpha5): xyz = (a5, 0, d5), rpy = (alpha5, 0, 0) -->
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 5 (wrist_2). m5 = 1.3 kg [R] (UR DH article, physical_parameters.yaml);
       COM = (0 0.0018 0.01634) m in DH frame 5 [R] (UR DH article);
       inertia about the COM in DH frame 5 axes, kg m^2 [R] (PR #256 measured values): ixx 0.00135617, iyy 0.00127827, izz 0.00096614, ixy -2.74e-06, ixz 4.44e-06, iyz -5.048e-05;
       PR #256 gives it with inertial rpy (-pi/2, 0, 0) on the ROS wrist_2_link, which equals the DH frame 5 axes [D] -->
  <link name="link5">
    <inertial>
      <origin xyz="0 0.0018 0.01634" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00135617" ixy="-2.74e-06" ixz="4.44e-06" iyy="0.00127827" iyz="-5.048e-05" izz="0.00096614"/>
    </inertial>
  </link>

  <!-- ===== Joint 6: wrist_3_joint =====
       DH row 6: d6 = 0.0996 m [R], a6 = 0 m [R], alpha6 = 0 rad [R], theta6 = q6 (no offset) [R]; UR DH article / default_kinematics.yaml
       limits -360 .. 360 deg [R] (joint_limits.yaml, UR5e User Manual), written in rad [D]
       velocity = pi rad/s [D] = 180 deg/s [R] (joint_limits.yaml max_velocity, UR5e User Manual)
       effort = 28 N m [R] maximum (peak) joint torque (joint_limits.yaml max_effort, UR article 'Max. joint torques') -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="link5"/>
    <child link="link6_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <link name="link6_rot"/>
  <joint name="link6_dh" type="fixed">
    <parent link="link6_rot"/>
    <child link="link6"/>
    <!-- Tz(d6) Tx(a6) Rx(alpha6): xyz = (a6, 0, d6), rpy = (alpha6, 0, 0) -->
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 6 (wrist_3). m6 = 0.365 kg [R] (UR DH article, physical_parameters.yaml);
       COM = (0 0 -0.001159) m in DH frame 6 [R] (UR DH article);
       inertia about the COM in DH frame 6 axes, kg m^2 [R] (PR #256 measured values): ixx 0.00018694, iyy 0.00018908, izz 0.00025756, ixy 6e-08, ixz -1.7e-07, iyz -9.2e-07;
       PR #256 gives it with rpy 0 on the ROS wrist_3_link, whose axes are parallel to DH frame 6 [D] -->
  <link name="link6">
    <inertial>
      <origin xyz="0 0 -0.001159" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.00018694" ixy="6e-08" ixz="-1.7e-07" iyy="0.00018908" iyz="-9.2e-07" izz="0.00025756"/>
    </inertial>
  </link>

  <!-- Tool flange frame: identical to DH frame 6 (identity transform, no tool) -->
  <joint name="tool0_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
