<?xml version="1.0"?>
<!-- Barrett WAM 7-DoF, written for declutter from docs/facts/wam.md.
     Kinematics: Barrett DH (MAN p.64, d7 = 0.06) in the JHU link-frame layout (docs/facts/wam.md §1.1-1.2);
     at q = 0 the tool plate is 1.256 m above the mounting face.
     Inertials: libbarrett wam7w.conf "Sept 2008" set A (docs/facts/wam.md §2.1), COM and tensor at the COM in
     the JHU link frames; base mass from AC-02 (§2.3).
     Limits: hard position limits from the manual, Table 6 (docs/facts/wam.md §1.3); effort and velocity as the
     JHU URDF (§4.2, §4.3); damping as JHU (§1.2).
     Geometry: primitives measured from the JHU mesh envelopes (docs/facts/wam.md §3); no meshes.
     Frame base_link: origin on the mounting face on the J1 axis, z up (declutter frame B).
     The gripper is not part of this file: its dimensions live in models/gripper.json and it is
     mounted on tool_plate, its TCP tcp_from_mount_m along tool_plate z. -->
<robot name="wam7">
  <link name="base_link">
    <inertial><origin xyz="-0.0202 0.0 0.08" rpy="0 0 0"/><mass value="9.97059584"/><inertia ixx="0.11" ixy="0" ixz="0" iyy="0.18" iyz="0" izz="0.12"/></inertial>
    <visual><origin xyz="-0.04 0.0 0.08" rpy="0.0 0.0 0.0"/><geometry><box size="0.36 0.28 0.16"/></geometry></visual>
    <collision><origin xyz="-0.04 0.0 0.08" rpy="0.0 0.0 0.0"/><geometry><box size="0.36 0.28 0.16"/></geometry></collision>
  </link>
  <link name="shoulder_yaw_link">
    <inertial><origin xyz="-0.00443 -0.00066 -0.12189" rpy="0 0 0"/><mass value="10.7677"/><inertia ixx="0.13488033" ixy="-0.00012485" ixz="0.00213041" iyy="0.0904633" iyz="-0.00068555" izz="0.11328369"/></inertial>
    <visual><origin xyz="0.0 0.0 -0.148" rpy="0.0 0.0 0.0"/><geometry><box size="0.28 0.348 0.076"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 -0.148" rpy="0.0 0.0 0.0"/><geometry><box size="0.28 0.348 0.076"/></geometry></collision>
    <visual><origin xyz="0.0 0.137 -0.01" rpy="0.0 0.0 0.0"/><geometry><box size="0.18 0.074 0.2"/></geometry></visual>
    <collision><origin xyz="0.0 0.137 -0.01" rpy="0.0 0.0 0.0"/><geometry><box size="0.18 0.074 0.2"/></geometry></collision>
    <visual><origin xyz="0.0 -0.137 -0.01" rpy="0.0 0.0 0.0"/><geometry><box size="0.18 0.074 0.2"/></geometry></visual>
    <collision><origin xyz="0.0 -0.137 -0.01" rpy="0.0 0.0 0.0"/><geometry><box size="0.18 0.074 0.2"/></geometry></collision>
  </link>
  <joint name="wam_j1" type="revolute">
    <parent link="base_link"/><child link="shoulder_yaw_link"/>
    <origin xyz="0.0 0.0 0.346" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60.0" velocity="2.0"/>
    <dynamics damping="0.9" friction="0.0"/>
  </joint>
  <link name="shoulder_pitch_link">
    <inertial><origin xyz="-0.00237 -0.01542 0.03106" rpy="0 0 0"/><mass value="3.8749"/><inertia ixx="0.02140958" ixy="-2.461e-05" ixz="0.00027172" iyy="0.01558906" iyz="0.0018192" izz="0.01377875"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0635" length="0.12"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0635" length="0.12"/></geometry></collision>
    <visual><origin xyz="0.0 -0.0545 0.0" rpy="1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.06" length="0.109"/></geometry></visual>
    <collision><origin xyz="0.0 -0.0545 0.0" rpy="1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.06" length="0.109"/></geometry></collision>
  </link>
  <joint name="wam_j2" type="revolute">
    <parent link="shoulder_yaw_link"/><child link="shoulder_pitch_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="60.0" velocity="2.0"/>
    <dynamics damping="0.25" friction="0.0"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="0.00674 3e-05 0.34249" rpy="0 0 0"/><mass value="1.8023"/><inertia ixx="0.05911077" ixy="7.38e-06" ixz="0.00249612" iyy="0.05927043" iyz="1.767e-05" izz="0.0032455"/></inertial>
    <visual><origin xyz="0.0 0.0 0.225" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.045" length="0.45"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.225" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.045" length="0.45"/></geometry></collision>
    <visual><origin xyz="0.04 0.0 0.515" rpy="0.0 0.0 0.0"/><geometry><box size="0.09 0.096 0.15"/></geometry></visual>
    <collision><origin xyz="0.04 0.0 0.515" rpy="0.0 0.0 0.0"/><geometry><box size="0.09 0.096 0.15"/></geometry></collision>
  </link>
  <joint name="wam_j3" type="revolute">
    <parent link="shoulder_pitch_link"/><child link="upper_arm_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="45.0" velocity="2.0"/>
    <dynamics damping="0.75" friction="0.0"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="-0.039466 -0.119277 6.8e-05" rpy="0 0 0"/><mass value="2.17266212"/><inertia ixx="0.01067491" ixy="0.00135557" ixz="4.503e-05" iyy="0.00282036" iyz="0.00011002" izz="0.01058659"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.053" length="0.089"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.053" length="0.089"/></geometry></collision>
    <visual><origin xyz="-0.045 -0.135 0.0" rpy="1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.05" length="0.23"/></geometry></visual>
    <collision><origin xyz="-0.045 -0.135 0.0" rpy="1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.05" length="0.23"/></geometry></collision>
  </link>
  <joint name="wam_j4" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0.045 0.0 0.55" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30.0" velocity="2.0"/>
    <dynamics damping="0.4" friction="0.0"/>
  </joint>
  <link name="wrist_yaw_link">
    <inertial><origin xyz="5.5e-05 0.001485 -0.028863" rpy="0 0 0"/><mass value="0.35655692"/><inertia ixx="0.00037112" ixy="-3e-08" ixz="8e-08" iyy="0.00038209" iyz="1.613e-05" izz="0.00019434"/></inertial>
    <visual><origin xyz="0.0 0.0 -0.0015" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0425" length="0.051"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 -0.0015" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0425" length="0.051"/></geometry></collision>
  </link>
  <joint name="wam_j5" type="revolute">
    <parent link="forearm_link"/><child link="wrist_yaw_link"/>
    <origin xyz="-0.045 -0.3 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="10.0" velocity="2.0"/>
    <dynamics damping="0.25" friction="0.0"/>
  </joint>
  <link name="wrist_pitch_link">
    <inertial><origin xyz="-5.9e-05 -0.024191 -0.016861" rpy="0 0 0"/><mass value="0.40915886"/><inertia ixx="0.00054889" ixy="1e-07" ixz="1.9e-07" iyy="0.00045133" iyz="4.43e-05" izz="0.00023846"/></inertial>
    <visual><origin xyz="0.0 -0.018 -0.007" rpy="0.0 0.0 0.0"/><geometry><box size="0.089 0.085 0.103"/></geometry></visual>
    <collision><origin xyz="0.0 -0.018 -0.007" rpy="0.0 0.0 0.0"/><geometry><box size="0.089 0.085 0.103"/></geometry></collision>
  </link>
  <joint name="wam_j6" type="revolute">
    <parent link="wrist_yaw_link"/><child link="wrist_pitch_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="10.0" velocity="2.0"/>
    <dynamics damping="0.05" friction="0.0"/>
  </joint>
  <link name="wrist_palm_link">
    <inertial><origin xyz="0.000148 7.3e-05 0.056648" rpy="0 0 0"/><mass value="0.0754827"/><inertia ixx="3.911e-05" ixy="1.9e-07" ixz="0" iyy="3.877e-05" iyz="0" izz="7.614e-05"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0565" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0445" length="0.017"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.0565" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.0445" length="0.017"/></geometry></collision>
  </link>
  <joint name="wam_j7" type="revolute">
    <parent link="wrist_pitch_link"/><child link="wrist_palm_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="10.0" velocity="2.0"/>
    <dynamics damping="0.05" friction="0.0"/>
  </joint>
  <link name="tool_plate"/>
  <joint name="tool_plate_joint" type="fixed">
    <parent link="wrist_palm_link"/><child link="tool_plate"/>
    <origin xyz="0.0 0.0 0.06" rpy="0 0 0"/>
  </joint>
</robot>
