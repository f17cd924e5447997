<?xml version="1.0"?>
<!--
  Unimation PUMA 560, standard Denavit-Hartenberg model.

  Sources
    [R] Peter Corke, Robotics Toolbox for Python, src/roboticstoolbox/models/DH/Puma560.py:
        kinematics and dynamics from P. Corke and B. Armstrong-Helouvry, "A search for consensus
        among model parameters reported for the PUMA 560 robot", ICRA 1994; joint limits from
        Wang and Chen, IEEE Trans. RA 7(4), 1991.
    [S] peak joint torques: attributed (second-hand) to Armstrong, Khatib and Burdick 1986, Table 7.
    [S] motor maximum speeds (back-EMF limits): attributed (second-hand) to Corke 1996, Table 2.18.
    [D] joint velocity limit = motor maximum speed / |G| (G = motor-to-joint gear ratio, [R] Puma560.py).
  Labels: [R] read from the named file, [S] second-hand, [D] derived, [A] assumed.

  Frames
    base_link is DH frame 0 (z up along joint 1, origin on the floor: d1 includes the pedestal,
    26.45 in, Puma560.py [R]). Joint j<i> rotates about z of DH frame i-1 (Rz(theta_i), identity origin), child link
    link<i>_rot; the fixed joint link<i>_dh applies Tz(d_i) Tx(a_i) Rx(alpha_i), so link<i> is DH
    frame i: frame_i = frame_(i-1) Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i). No joint offsets.
    tool0 coincides with DH frame 6 (the flange).

  Inertials
    Mass, centre of mass (in DH frame i) and inertia about the centre of mass (in DH frame i axes,
    all products zero) as in Puma560.py [R] (its order is Ixx, Iyy, Izz, Ixy, Iyz, Ixz).
    Link 1 has m = 0 [R] (Armstrong found no value; m1 does not enter the joint torques) and only
    Iyy = 0.35 kg m^2 [R]; y of DH frame 1 is the joint-1 axis, so this is the inertia about the
    waist axis. The published tensors of links 1 and 3 do not satisfy the triangle inequality;
    they are kept as published. Motor (rotor) inertia, gear ratios and friction are in robot.toml.
-->
<robot name="puma560">
  <!-- DH frame 0 -->
  <link name="base_link"/>

  <!-- ===== Joint 1 (waist) =====
       DH row 1: d1 = 0.67183 m [R], a1 = 0 m [R], alpha1 = pi/2 rad [R], theta1 = q1 (no offset) [R]; Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994)
       limits -160 .. 160 deg [R] (Puma560.py qlim, Wang & Chen 1991), written in rad [D]
       velocity = 1.916593 rad/s [D] = motor max speed 120 rad/s [S] (Corke 1996, Table 2.18, back-EMF limit) / |G1| = 62.6111 [R]
       effort = 97.6 N m [S] peak joint torque (Armstrong, Khatib & Burdick 1986, Table 7) -->
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" velocity="1.9165930641691329" effort="97.6"/>
  </joint>
  <link name="link1_rot"/>
  <joint name="link1_dh" type="fixed">
    <parent link="link1_rot"/>
    <child link="link1"/>
    <!-- Tz(d1) Tx(a1) Rx(alpha1): xyz = (a1, 0, d1), rpy = (alpha1, 0, 0) -->
    <origin xyz="0 0 0.67183" rpy="1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 1. Inertial from Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994) [R]:
       m1 = 0 kg [R]; COM r1 = (0 0 0) m in DH frame 1 [R];
       inertia about the COM, DH frame 1 axes: Ixx = 0, Iyy = 0.35, Izz = 0, Ixy = Iyz = Ixz = 0 kg m^2 [R]
       m1 = 0 is the published value (not a placeholder); the Iyy = 0.35 kg m^2 about the joint-1 axis
       carries link 1's dynamics. Pinocchio accepts a zero mass here (checked), so no mass is assumed. -->
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0"/>
    </inertial>
  </link>

  <!-- ===== Joint 2 (shoulder) =====
       DH row 2: d2 = 0 m [R], a2 = 0.4318 m [R], alpha2 = 0 rad [R], theta2 = q2 (no offset) [R]; Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994)
       limits -110 .. 110 deg [R] (Puma560.py qlim, Wang & Chen 1991), written in rad [D]
       velocity = 1.511849 rad/s [D] = motor max speed 163 rad/s [S] (Corke 1996, Table 2.18, back-EMF limit) / |G2| = 107.815 [R]
       effort = 186.4 N m [S] peak joint torque (Armstrong, Khatib & Burdick 1986, Table 7) -->
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="1.9198621771937625" velocity="1.5118490006028846" effort="186.4"/>
  </joint>
  <link name="link2_rot"/>
  <joint name="link2_dh" type="fixed">
    <parent link="link2_rot"/>
    <child link="link2"/>
    <!-- Tz(d2) Tx(a2) Rx(alpha2): xyz = (a2, 0, d2), rpy = (alpha2, 0, 0) -->
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 2. Inertial from Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994) [R]:
       m2 = 17.4 kg [R]; COM r2 = (-0.3638 0.006 0.2275) m in DH frame 2 [R];
       inertia about the COM, DH frame 2 axes: Ixx = 0.13, Iyy = 0.524, Izz = 0.539, Ixy = Iyz = Ixz = 0 kg m^2 [R] -->
  <link name="link2">
    <inertial>
      <origin xyz="-0.3638 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>

  <!-- ===== Joint 3 (elbow) =====
       DH row 3: d3 = 0.15005 m [R], a3 = 0.0203 m [R], alpha3 = -pi/2 rad [R], theta3 = q3 (no offset) [R]; Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994)
       limits -135 .. 135 deg [R] (Puma560.py qlim, Wang & Chen 1991), written in rad [D]
       velocity = 2.401953 rad/s [D] = motor max speed 129 rad/s [S] (Corke 1996, Table 2.18, back-EMF limit) / |G3| = 53.7063 [R]
       effort = 89.4 N m [S] peak joint torque (Armstrong, Khatib & Burdick 1986, Table 7) -->
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" velocity="2.4019528435211512" effort="89.4"/>
  </joint>
  <link name="link3_rot"/>
  <joint name="link3_dh" type="fixed">
    <parent link="link3_rot"/>
    <child link="link3"/>
    <!-- Tz(d3) Tx(a3) Rx(alpha3): xyz = (a3, 0, d3), rpy = (alpha3, 0, 0) -->
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 3. Inertial from Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994) [R]:
       m3 = 4.8 kg [R]; COM r3 = (-0.0203 -0.0141 0.07) m in DH frame 3 [R];
       inertia about the COM, DH frame 3 axes: Ixx = 0.066, Iyy = 0.086, Izz = 0.0125, Ixy = Iyz = Ixz = 0 kg m^2 [R] -->
  <link name="link3">
    <inertial>
      <origin xyz="-0.0203 -0.0141 0.07" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>

  <!-- ===== Joint 4 (wrist roll) =====
       DH row 4: d4 = 0.4318 m [R], a4 = 0 m [R], alpha4 = pi/2 rad [R], theta4 = q4 (no offset) [R]; Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994)
       limits -266 .. 266 deg [R] (Puma560.py qlim, Wang & Chen 1991), written in rad [D]
       velocity = 5.339548 rad/s [D] = motor max speed 406 rad/s [S] (Corke 1996, Table 2.18, back-EMF limit) / |G4| = 76.0364 [R]
       effort = 24.2 N m [S] peak joint torque (Armstrong, Khatib & Burdick 1986, Table 7) -->
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" velocity="5.339547900742276" effort="24.2"/>
  </joint>
  <link name="link4_rot"/>
  <joint name="link4_dh" type="fixed">
    <parent link="link4_rot"/>
    <child link="link4"/>
    <!-- Tz(d4) Tx(a4) Rx(alpha4): xyz = (a4, 0, d4), rpy = (alpha4, 0, 0) -->
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 4. Inertial from Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994) [R]:
       m4 = 0.82 kg [R]; COM r4 = (0 0.019 0) m in DH frame 4 [R];
       inertia about the COM, DH frame 4 axes: Ixx = 0.0018, Iyy = 0.0013, Izz = 0.0018, Ixy = Iyz = Ixz = 0 kg m^2 [R] -->
  <link name="link4">
    <inertial>
      <origin xyz="0 0.019 0" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
  </link>

  <!-- ===== Joint 5 (wrist bend) =====
       DH row 5: d5 = 0 m [R], a5 = 0 m [R], alpha5 = -pi/2 rad [R], theta5 = q5 (no offset) [R]; Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994)
       limits -100 .. 100 deg [R] (Puma560.py qlim, Wang & Chen 1991), written in rad [D]
       velocity = 5.088775 rad/s [D] = motor max speed 366 rad/s [S] (Corke 1996, Table 2.18, back-EMF limit) / |G5| = 71.923 [R]
       effort = 20.1 N m [S] peak joint torque (Armstrong, Khatib & Burdick 1986, Table 7) -->
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="5.088775496016573" effort="20.1"/>
  </joint>
  <link name="link5_rot"/>
  <joint name="link5_dh" type="fixed">
    <parent link="link5_rot"/>
    <child link="link5"/>
    <!-- Tz(d5) Tx(a5) Rx(alpha5): xyz = (a5, 0, d5), rpy = (alpha5, 0, 0) -->
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- DH frame 5. Inertial from Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994) [R]:
       m5 = 0.34 kg [R]; COM r5 = (0 0 0) m in DH frame 5 [R];
       inertia about the COM, DH frame 5 axes: Ixx = 0.0003, Iyy = 0.0004, Izz = 0.0003, Ixy = Iyz = Ixz = 0 kg m^2 [R] -->
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <!-- ===== Joint 6 (wrist swivel) =====
       DH row 6: d6 = 0 m [R], a6 = 0 m [R], alpha6 = 0 rad [R], theta6 = q6 (no offset) [R]; Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994)
       limits -266 .. 266 deg [R] (Puma560.py qlim, Wang & Chen 1991), written in rad [D]
       velocity = 5.737684 rad/s [D] = motor max speed 440 rad/s [S] (Corke 1996, Table 2.18, back-EMF limit) / |G6| = 76.686 [R]
       effort = 21.3 N m [S] peak joint torque (Armstrong, Khatib & Burdick 1986, Table 7) -->
  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6_rot"/>
    <!-- Rz(theta): identity origin in the parent DH frame, axis z -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" velocity="5.737683540672352" effort="21.3"/>
  </joint>
  <link name="link6_rot"/>
  <joint name="link6_dh" type="fixed">
    <parent link="link6_rot"/>
    <child link="link6"/>
    <!-- Tz(d6) Tx(a6) Rx(alpha6): xyz = (a6, 0, d6), rpy = (alpha6, 0, 0) -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 6. Inertial from Corke RTB-python Puma560.py (Corke & Armstrong-Helouvry 1994) [R]:
       m6 = 0.09 kg [R]; COM r6 = (0 0 0.032) m in DH frame 6 [R];
       inertia about the COM, DH frame 6 axes: Ixx = 0.00015, Iyy = 0.00015, Izz = 4e-05, Ixy = Iyz = Ixz = 0 kg m^2 [R] -->
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
  </link>

  <!-- Flange / tool frame: identical to DH frame 6 (identity transform, no tool) -->
  <joint name="tool0_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
