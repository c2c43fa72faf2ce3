<!-- Barrett WAM 7-DoF as MJCF, hand-written for declutter to match models/wam.urdf exactly.

     models/wam.urdf is the source of the kinematics; tests/sim/urdf_mjcf_test.cc proves that the
     two agree (TCP forward kinematics at 1,000 seeded joint vectors to 1e-9 m / 1e-9 rad) and that
     the URDF matches Barrett's DH table. Change both files together.

     Bodies are the URDF links; each body's pos/quat is the URDF joint origin (xyz, rpy), its hinge
     axis is 0 0 1 in the child frame, as in the URDF. quat = (cos(a/2), sin(a/2), 0, 0) for rpy (a, 0, 0):
     0.7071067811865476 = cos(pi/4) = sin(pi/4).

     Joints (docs/facts/wam.md):
     - range: the URDF limits (manual Table 6, docs/facts/wam.md §1.3), limited="true" (MuJoCo 2.2.2 needs it).
     - armature: reflected rotor inertia, Barrett's btclient rotorI row (docs/facts/wam.md §2.4):
       0.201 0.182 0.067 0.034 0.0033224 0.0033224 0.000466939 kg m^2.
     - damping: the JHU URDF values k*b, b = 0.5 (docs/facts/wam.md §1.2), as in models/wam.urdf:
       0.9 0.25 0.75 0.4 0.25 0.05 0.05 N m s/rad.
     - frictionloss: 0 on every joint, as JHU (friction 0, docs/facts/wam.md §1.2) and models/wam.urdf. Barrett
       publishes no joint friction; UW's MuJoCo values (4.5 ... 0.1 N m) belong to position actuators
       with huge damping, and with our PD controller (no integral term) dry friction would only add a
       steady-state error.
     Inertials: libbarrett wam7w.conf set A (docs/facts/wam.md §2.1), COM and full tensor at the COM in the link
     frame (fullinertia = ixx iyy izz ixy ixz iyz), as in the URDF.
     Geometry: the URDF's primitives (docs/facts/wam.md §3); URDF cylinders become MJCF cylinders (fromto along
     the URDF cylinder axis, same radius and length).
     Collisions: robot geoms are class "robot" (contype 2, conaffinity 1): they collide with the
     table, the bin and the objects (contype 1, conaffinity 3) but not with each other.
     Actuators: wam_j1_motor .. wam_j7_motor, torque motors with gear 1, ctrl clipped to the URDF
     effort limits (60 60 45 30 10 10 10 N m); sim/world.h's joint controller drives them.
     The gripper is not in this file: sim/world.cc builds it from models/gripper.json and mounts it on
     the site tool_plate. -->
<mujoco model="wam7">
  <compiler angle="radian" autolimits="false"/>
  <option timestep="0.002"/>
  <default>
    <default class="robot">
      <geom contype="2" conaffinity="1" rgba="0.85 0.85 0.88 1" group="1"/>
      <joint type="hinge" axis="0 0 1" limited="true"/>
      <motor gear="1" ctrllimited="true"/>
    </default>
  </default>
  <worldbody>
    <body name="base_link" childclass="robot">
      <inertial pos="-0.0202 0 0.08" mass="9.97059584" fullinertia="0.11 0.18 0.12 0 0 0"/>
      <geom name="base_link_box" type="box" pos="-0.04 0 0.08" size="0.18 0.14 0.08"/>
      <body name="shoulder_yaw_link" pos="0 0 0.346">
        <joint name="wam_j1" range="-2.6 2.6" armature="0.201" damping="0.9" frictionloss="0"/>
        <inertial pos="-0.00443 -0.00066 -0.12189" mass="10.7677"
                  fullinertia="0.13488033 0.0904633 0.11328369 -0.00012485 0.00213041 -0.00068555"/>
        <geom name="shoulder_yaw_link_housing" type="box" pos="0 0 -0.148" size="0.14 0.174 0.038"/>
        <geom name="shoulder_yaw_link_ear_left" type="box" pos="0 0.137 -0.01" size="0.09 0.037 0.1"/>
        <geom name="shoulder_yaw_link_ear_right" type="box" pos="0 -0.137 -0.01" size="0.09 0.037 0.1"/>
        <body name="shoulder_pitch_link" pos="0 0 0" quat="0.7071067811865476 -0.7071067811865476 0 0">
          <joint name="wam_j2" range="-2.0 2.0" armature="0.182" damping="0.25" frictionloss="0"/>
          <inertial pos="-0.00237 -0.01542 0.03106" mass="3.8749"
                    fullinertia="0.02140958 0.01558906 0.01377875 -2.461e-05 0.00027172 0.0018192"/>
          <geom name="shoulder_pitch_link_hub" type="cylinder" fromto="0 0 -0.06 0 0 0.06" size="0.0635"/>
          <geom name="shoulder_pitch_link_neck" type="cylinder" fromto="0 0 0 0 -0.109 0" size="0.06"/>
          <body name="upper_arm_link" pos="0 0 0" quat="0.7071067811865476 0.7071067811865476 0 0">
            <joint name="wam_j3" range="-2.8 2.8" armature="0.067" damping="0.75" frictionloss="0"/>
            <inertial pos="0.00674 3e-05 0.34249" mass="1.8023"
                      fullinertia="0.05911077 0.05927043 0.0032455 7.38e-06 0.00249612 1.767e-05"/>
            <geom name="upper_arm_link_tube" type="cylinder" fromto="0 0 0 0 0 0.45" size="0.045"/>
            <geom name="upper_arm_link_clevis" type="box" pos="0.04 0 0.515" size="0.045 0.048 0.075"/>
            <body name="forearm_link" pos="0.045 0 0.55" quat="0.7071067811865476 -0.7071067811865476 0 0">
              <joint name="wam_j4" range="-0.9 3.1" armature="0.034" damping="0.4" frictionloss="0"/>
              <inertial pos="-0.039466 -0.119277 6.8e-05" mass="2.17266212"
                        fullinertia="0.01067491 0.00282036 0.01058659 0.00135557 4.503e-05 0.00011002"/>
              <geom name="forearm_link_hub" type="cylinder" fromto="0 0 -0.0445 0 0 0.0445" size="0.053"/>
              <geom name="forearm_link_tube" type="cylinder" fromto="-0.045 -0.02 0 -0.045 -0.25 0" size="0.05"/>
              <body name="wrist_yaw_link" pos="-0.045 -0.3 0" quat="0.7071067811865476 0.7071067811865476 0 0">
                <joint name="wam_j5" range="-4.76 1.24" armature="0.0033224" damping="0.25" frictionloss="0"/>
                <inertial pos="5.5e-05 0.001485 -0.028863" mass="0.35655692"
                          fullinertia="0.00037112 0.00038209 0.00019434 -3e-08 8e-08 1.613e-05"/>
                <geom name="wrist_yaw_link_disc" type="cylinder" fromto="0 0 -0.027 0 0 0.024" size="0.0425"/>
                <body name="wrist_pitch_link" pos="0 0 0" quat="0.7071067811865476 -0.7071067811865476 0 0">
                  <joint name="wam_j6" range="-1.6 1.6" armature="0.0033224" damping="0.05" frictionloss="0"/>
                  <inertial pos="-5.9e-05 -0.024191 -0.016861" mass="0.40915886"
                            fullinertia="0.00054889 0.00045133 0.00023846 1e-07 1.9e-07 4.43e-05"/>
                  <geom name="wrist_pitch_link_yoke" type="box" pos="0 -0.018 -0.007" size="0.0445 0.0425 0.0515"/>
                  <body name="wrist_palm_link" pos="0 0 0" quat="0.7071067811865476 0.7071067811865476 0 0">
                    <joint name="wam_j7" range="-3.0 3.0" armature="0.000466939" damping="0.05" frictionloss="0"/>
                    <inertial pos="0.000148 7.3e-05 0.056648" mass="0.0754827"
                              fullinertia="3.911e-05 3.877e-05 7.614e-05 1.9e-07 0 0"/>
                    <geom name="wrist_palm_link_plate" type="cylinder" fromto="0 0 0.048 0 0 0.065" size="0.0445"/>
                    <site name="tool_plate" pos="0 0 0.06" size="0.005"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="wam_j1_motor" class="robot" joint="wam_j1" ctrlrange="-60 60"/>
    <motor name="wam_j2_motor" class="robot" joint="wam_j2" ctrlrange="-60 60"/>
    <motor name="wam_j3_motor" class="robot" joint="wam_j3" ctrlrange="-45 45"/>
    <motor name="wam_j4_motor" class="robot" joint="wam_j4" ctrlrange="-30 30"/>
    <motor name="wam_j5_motor" class="robot" joint="wam_j5" ctrlrange="-10 10"/>
    <motor name="wam_j6_motor" class="robot" joint="wam_j6" ctrlrange="-10 10"/>
    <motor name="wam_j7_motor" class="robot" joint="wam_j7" ctrlrange="-10 10"/>
  </actuator>
</mujoco>
