<!--
  mocca humanoid: the project's own torque-controlled humanoid (MJCF for MuJoCo 2.2.2).
  Written from scratch for mocca; primitive geoms only (boxes, capsules, cylinders, spheres), no meshes.

  Units: SI (m, kg, s, N, N*m), angles in radians.
  Structure: floating base "pelvis" (free joint "root"), 24 actuated hinge joints, one torque motor
  each (gear 1, ctrl in N*m):
    legs  (x2): hip_yaw (z), hip_roll (x), hip_pitch (y), knee (y), ankle_pitch (y), ankle_roll (x)
    torso     : torso_yaw (z), torso_pitch (y)
    arms  (x2): shoulder_pitch (y), shoulder_roll (x), shoulder_yaw (z), elbow (y)
    neck      : neck_yaw (z), neck_pitch (y)
  Sign conventions (x forward, y left, z up in the zero pose): positive pitch tilts a link's lower end
  backwards, so hip flexion and elbow flexion are negative, knee flexion is positive; positive roll on
  the left side is abduction.
  qpos order: root (x y z qw qx qy qz), then left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee, left_ankle_pitch, left_ankle_roll, right_hip_yaw, right_hip_roll, right_hip_pitch, right_knee, right_ankle_pitch, right_ankle_roll, torso_yaw, torso_pitch, left_shoulder_pitch, left_shoulder_roll, left_shoulder_yaw, left_elbow, right_shoulder_pitch, right_shoulder_roll, right_shoulder_yaw, right_elbow, neck_yaw, neck_pitch.

  Masses (kg): pelvis 11.0, torso 22.0 (+ torso_yaw_link 1.0), head 3.6 (+ neck 0.4),
    per leg: hip_yaw_link 0.8, hip_roll_link 1.2, thigh 6.0, shin 3.8, ankle_link 0.3, foot 1.2,
    per arm: shoulder 0.6, shoulder_roll_link 0.6, upper_arm 1.8, forearm+hand 1.5.
    Total 73.6 kg. Inertias: solid box / cylinder / sphere of that mass and the body's geometry.
  Sizes (m): thigh 0.38, shin 0.38, ankle centre 0.08 above the sole, hips 0.2 apart,
    shoulders 0.4 apart, upper arm 0.28, forearm 0.27. Zero pose: pelvis origin at z = 0.94.
  Soles: box half-extents 0.11 x 0.06 x 0.015 (0.22 x 0.12 m footprint); sites left_sole / right_sole at the
    centre of the bottom face, axes aligned with the foot (x forward, z up). The ankle pitch and roll axes
    intersect at the ankle centre, 0.08 m straight above the sole centre.
  Collisions: every geom contype="1" conaffinity="0" (no self-collision; collides with world geoms that
    have contype="0" conaffinity="1"). Soles: condim 3, friction 1. This file has NO floor and no light:
    the world that includes it adds terrain and lights. Foot geoms are in group 0, the rest in group 1.
  Joint limits: every joint limited="true" (autolimits is off in 2.2.2); knee 0..2.4 (no hyperextension);
    ankle pitch -1.27..0.8 (dorsiflexion to TALOS's 1.27 rad: README.md, "Ankle ranges").
  Torque limits (N*m): hip yaw 150, hip roll 200, hip pitch 200, knee 300, ankle pitch 200, ankle roll 150,
    torso 200, shoulders 80, elbows 60, neck 20. Joint damping 0.5 (legs, torso), 0.3 (arms), 0.2 (neck),
    armature 0.05 (legs), 0.04 (torso), 0.02 (arms), 0.01 (neck); no frictionloss.
  Keyframes: "stand" (first): knees 0.70 rad, hip pitch and ankle pitch chosen so that the torso is upright,
    the soles are flat with their bottom faces on z = 0 and the CoM is over the feet midpoint (x = y = 0);
    feet 0.20 m apart, arms slightly abducted and bent; CoM height 0.925 m. "zero": all joints 0, soles on z = 0.
  Integrator: implicit, dt = 1 ms (joint damping integrated implicitly; Euler works as well).
  See README.md next to this file for the tables and how the model was verified.
-->
<mujoco model="mocca_humanoid">
  <compiler angle="radian" autolimits="false"/>
  <option timestep="0.001" integrator="implicit"/>
  <size nconmax="200" njmax="1000"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <worldbody>
    <body name="pelvis" pos="0 0 0.94">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="11" diaginertia="0.0898333 0.0476667 0.101567"/>
      <geom name="pelvis_geom" type="box" pos="0 0 0" size="0.09 0.14 0.07" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
      <site name="imu" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <body name="left_hip_yaw_link" pos="0 0.1 -0.1">
        <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.00074 0.00074 0.001"/>
        <joint name="left_hip_yaw" type="hinge" axis="0 0 1" limited="true" range="-0.6 0.9" damping="0.5" armature="0.05"/>
        <geom name="left_hip_yaw_geom" type="cylinder" pos="0 0 0.03" size="0.05 0.03" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
        <body name="left_hip_roll_link" pos="0 0 0">
          <inertial pos="0 0 0" mass="1.2" diaginertia="0.001815 0.0023475 0.0023475"/>
          <joint name="left_hip_roll" type="hinge" axis="1 0 0" limited="true" range="-0.4 0.7" damping="0.5" armature="0.05"/>
          <geom name="left_hip_roll_geom" type="cylinder" pos="0 0 0" quat="0.707107 0 0.707107 0" size="0.055 0.06" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
          <body name="left_thigh" pos="0 0 0">
            <inertial pos="0 0 -0.1634" mass="6" diaginertia="0.0776 0.0776 0.0108"/>
            <joint name="left_hip_pitch" type="hinge" axis="0 1 0" limited="true" range="-2.2 0.6" damping="0.5" armature="0.05"/>
            <geom name="left_thigh_geom" type="capsule" fromto="0 0 -0.05 0 0 -0.32" size="0.06" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
            <geom name="left_hip_pitch_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.06 0.05" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="left_shin" pos="0 0 -0.38">
              <inertial pos="0 0 -0.152" mass="3.8" diaginertia="0.0476504 0.0476504 0.0038475"/>
              <joint name="left_knee" type="hinge" axis="0 1 0" limited="true" range="0 2.4" damping="0.5" armature="0.05"/>
              <geom name="left_knee_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.055 0.045" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
              <geom name="left_shin_geom" type="capsule" fromto="0 0 -0.05 0 0 -0.33" size="0.045" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
              <body name="left_ankle_link" pos="0 0 -0.38">
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.000251875 0.00018375 0.000251875"/>
                <joint name="left_ankle_pitch" type="hinge" axis="0 1 0" limited="true" range="-1.27 0.8" damping="0.5" armature="0.05"/>
                <geom name="left_ankle_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.035 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
                <body name="left_foot" pos="0 0 0">
                  <inertial pos="0 0 -0.055" mass="1.2" diaginertia="0.00169 0.00509 0.00628"/>
                  <joint name="left_ankle_roll" type="hinge" axis="1 0 0" limited="true" range="-0.45 0.45" damping="0.5" armature="0.05"/>
                  <geom name="left_ankle_block" type="box" pos="0 0 -0.035" size="0.04 0.035 0.03" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="left_sole_geom" type="box" pos="0 0 -0.065" size="0.11 0.06 0.015" rgba="0.2 0.2 0.22 1" contype="1" conaffinity="0" group="0" condim="3" friction="1 0.005 0.0001"/>
                  <site name="left_sole" pos="0 0 -0.08" size="0.01" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_yaw_link" pos="0 -0.1 -0.1">
        <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.00074 0.00074 0.001"/>
        <joint name="right_hip_yaw" type="hinge" axis="0 0 1" limited="true" range="-0.9 0.6" damping="0.5" armature="0.05"/>
        <geom name="right_hip_yaw_geom" type="cylinder" pos="0 0 0.03" size="0.05 0.03" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
        <body name="right_hip_roll_link" pos="0 0 0">
          <inertial pos="0 0 0" mass="1.2" diaginertia="0.001815 0.0023475 0.0023475"/>
          <joint name="right_hip_roll" type="hinge" axis="1 0 0" limited="true" range="-0.7 0.4" damping="0.5" armature="0.05"/>
          <geom name="right_hip_roll_geom" type="cylinder" pos="0 0 0" quat="0.707107 0 0.707107 0" size="0.055 0.06" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
          <body name="right_thigh" pos="0 0 0">
            <inertial pos="0 0 -0.1634" mass="6" diaginertia="0.0776 0.0776 0.0108"/>
            <joint name="right_hip_pitch" type="hinge" axis="0 1 0" limited="true" range="-2.2 0.6" damping="0.5" armature="0.05"/>
            <geom name="right_thigh_geom" type="capsule" fromto="0 0 -0.05 0 0 -0.32" size="0.06" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
            <geom name="right_hip_pitch_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.06 0.05" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="right_shin" pos="0 0 -0.38">
              <inertial pos="0 0 -0.152" mass="3.8" diaginertia="0.0476504 0.0476504 0.0038475"/>
              <joint name="right_knee" type="hinge" axis="0 1 0" limited="true" range="0 2.4" damping="0.5" armature="0.05"/>
              <geom name="right_knee_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.055 0.045" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
              <geom name="right_shin_geom" type="capsule" fromto="0 0 -0.05 0 0 -0.33" size="0.045" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
              <body name="right_ankle_link" pos="0 0 -0.38">
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.000251875 0.00018375 0.000251875"/>
                <joint name="right_ankle_pitch" type="hinge" axis="0 1 0" limited="true" range="-1.27 0.8" damping="0.5" armature="0.05"/>
                <geom name="right_ankle_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.035 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
                <body name="right_foot" pos="0 0 0">
                  <inertial pos="0 0 -0.055" mass="1.2" diaginertia="0.00169 0.00509 0.00628"/>
                  <joint name="right_ankle_roll" type="hinge" axis="1 0 0" limited="true" range="-0.45 0.45" damping="0.5" armature="0.05"/>
                  <geom name="right_ankle_block" type="box" pos="0 0 -0.035" size="0.04 0.035 0.03" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="right_sole_geom" type="box" pos="0 0 -0.065" size="0.11 0.06 0.015" rgba="0.2 0.2 0.22 1" contype="1" conaffinity="0" group="0" condim="3" friction="1 0.005 0.0001"/>
                  <site name="right_sole" pos="0 0 -0.08" size="0.01" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="torso_yaw_link" pos="0 0 0.08">
        <inertial pos="0 0 0" mass="1" diaginertia="0.001525 0.001525 0.00245"/>
        <joint name="torso_yaw" type="hinge" axis="0 0 1" limited="true" range="-1 1" damping="0.5" armature="0.04"/>
        <geom name="torso_yaw_geom" type="cylinder" pos="0 0 0" size="0.07 0.03" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
        <body name="torso" pos="0 0 0.05">
          <inertial pos="0 0 0.2" mass="22" diaginertia="0.481067 0.366667 0.261067"/>
          <joint name="torso_pitch" type="hinge" axis="0 1 0" limited="true" range="-0.35 1" damping="0.5" armature="0.04"/>
          <geom name="torso_geom" type="box" pos="0 0 0.21" size="0.1 0.16 0.19" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
          <geom name="torso_pitch_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.06 0.08" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
          <body name="left_shoulder" pos="0 0.2 0.36">
            <inertial pos="0 0.01 0" mass="0.6" diaginertia="0.00062375 0.0006075 0.00062375"/>
            <joint name="left_shoulder_pitch" type="hinge" axis="0 1 0" limited="true" range="-3 1.2" damping="0.3" armature="0.02"/>
            <geom name="left_shoulder_geom" type="cylinder" pos="0 0.01 0" quat="0.707107 0.707107 0 0" size="0.045 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="left_shoulder_roll_link" pos="0 0 0">
              <inertial pos="0 0 -0.03" mass="0.6" diaginertia="0.0006075 0.00062375 0.00062375"/>
              <joint name="left_shoulder_roll" type="hinge" axis="1 0 0" limited="true" range="-0.3 2.8" damping="0.3" armature="0.02"/>
              <geom name="left_shoulder_roll_geom" type="cylinder" pos="0 0 -0.03" quat="0.707107 0 0.707107 0" size="0.04 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
              <body name="left_upper_arm" pos="0 0 0">
                <inertial pos="0 0 -0.14" mass="1.8" diaginertia="0.01248 0.01248 0.00144"/>
                <joint name="left_shoulder_yaw" type="hinge" axis="0 0 1" limited="true" range="-1.6 1.6" damping="0.3" armature="0.02"/>
                <geom name="left_upper_arm_geom" type="capsule" fromto="0 0 -0.07 0 0 -0.25" size="0.04" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
                <body name="left_forearm" pos="0 0 -0.28">
                  <inertial pos="0 0 -0.13" mass="1.5" diaginertia="0.0097125 0.0097125 0.0012"/>
                  <joint name="left_elbow" type="hinge" axis="0 1 0" limited="true" range="-2.4 0" damping="0.3" armature="0.02"/>
                  <geom name="left_elbow_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.04 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="left_forearm_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.21" size="0.035" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="left_hand_geom" type="sphere" pos="0 0 -0.27" size="0.045" rgba="0.9 0.45 0.1 1" contype="1" conaffinity="0" group="1"/>
                  <site name="left_hand" pos="0 0 -0.27" size="0.01" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
          <body name="right_shoulder" pos="0 -0.2 0.36">
            <inertial pos="0 -0.01 0" mass="0.6" diaginertia="0.00062375 0.0006075 0.00062375"/>
            <joint name="right_shoulder_pitch" type="hinge" axis="0 1 0" limited="true" range="-3 1.2" damping="0.3" armature="0.02"/>
            <geom name="right_shoulder_geom" type="cylinder" pos="0 -0.01 0" quat="0.707107 0.707107 0 0" size="0.045 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="right_shoulder_roll_link" pos="0 0 0">
              <inertial pos="0 0 -0.03" mass="0.6" diaginertia="0.0006075 0.00062375 0.00062375"/>
              <joint name="right_shoulder_roll" type="hinge" axis="1 0 0" limited="true" range="-2.8 0.3" damping="0.3" armature="0.02"/>
              <geom name="right_shoulder_roll_geom" type="cylinder" pos="0 0 -0.03" quat="0.707107 0 0.707107 0" size="0.04 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
              <body name="right_upper_arm" pos="0 0 0">
                <inertial pos="0 0 -0.14" mass="1.8" diaginertia="0.01248 0.01248 0.00144"/>
                <joint name="right_shoulder_yaw" type="hinge" axis="0 0 1" limited="true" range="-1.6 1.6" damping="0.3" armature="0.02"/>
                <geom name="right_upper_arm_geom" type="capsule" fromto="0 0 -0.07 0 0 -0.25" size="0.04" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
                <body name="right_forearm" pos="0 0 -0.28">
                  <inertial pos="0 0 -0.13" mass="1.5" diaginertia="0.0097125 0.0097125 0.0012"/>
                  <joint name="right_elbow" type="hinge" axis="0 1 0" limited="true" range="-2.4 0" damping="0.3" armature="0.02"/>
                  <geom name="right_elbow_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.04 0.04" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="right_forearm_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.21" size="0.035" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="right_hand_geom" type="sphere" pos="0 0 -0.27" size="0.045" rgba="0.9 0.45 0.1 1" contype="1" conaffinity="0" group="1"/>
                  <site name="right_hand" pos="0 0 -0.27" size="0.01" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
          <body name="neck" pos="0 0 0.42">
            <inertial pos="0 0 0.03" mass="0.4" diaginertia="0.00021 0.00021 0.00018"/>
            <joint name="neck_yaw" type="hinge" axis="0 0 1" limited="true" range="-1.3 1.3" damping="0.2" armature="0.01"/>
            <geom name="neck_geom" type="capsule" fromto="0 0 0 0 0 0.06" size="0.03" rgba="0.25 0.27 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="head" pos="0 0 0.06">
              <inertial pos="0.01 0 0.1" mass="3.6" diaginertia="0.0144 0.0144 0.0144"/>
              <joint name="neck_pitch" type="hinge" axis="0 1 0" limited="true" range="-0.6 0.8" damping="0.2" armature="0.01"/>
              <geom name="head_geom" type="sphere" pos="0 0 0.1" size="0.1" rgba="0.75 0.77 0.8 1" contype="1" conaffinity="0" group="1"/>
              <geom name="visor_geom" type="box" pos="0.075 0 0.11" size="0.04 0.07 0.025" rgba="0.9 0.45 0.1 1" contype="1" conaffinity="0" group="1"/>
              <site name="head_site" pos="0 0 0.1" size="0.01" rgba="0 1 0 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="left_hip_yaw_motor" joint="left_hip_yaw" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="left_hip_roll_motor" joint="left_hip_roll" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="left_hip_pitch_motor" joint="left_hip_pitch" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="left_knee_motor" joint="left_knee" gear="1" ctrllimited="true" ctrlrange="-300 300"/>
    <motor name="left_ankle_pitch_motor" joint="left_ankle_pitch" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="left_ankle_roll_motor" joint="left_ankle_roll" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="right_hip_yaw_motor" joint="right_hip_yaw" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="right_hip_roll_motor" joint="right_hip_roll" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="right_hip_pitch_motor" joint="right_hip_pitch" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="right_knee_motor" joint="right_knee" gear="1" ctrllimited="true" ctrlrange="-300 300"/>
    <motor name="right_ankle_pitch_motor" joint="right_ankle_pitch" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="right_ankle_roll_motor" joint="right_ankle_roll" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="torso_yaw_motor" joint="torso_yaw" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="torso_pitch_motor" joint="torso_pitch" gear="1" ctrllimited="true" ctrlrange="-200 200"/>
    <motor name="left_shoulder_pitch_motor" joint="left_shoulder_pitch" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="left_shoulder_roll_motor" joint="left_shoulder_roll" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="left_shoulder_yaw_motor" joint="left_shoulder_yaw" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="left_elbow_motor" joint="left_elbow" gear="1" ctrllimited="true" ctrlrange="-60 60"/>
    <motor name="right_shoulder_pitch_motor" joint="right_shoulder_pitch" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="right_shoulder_roll_motor" joint="right_shoulder_roll" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="right_shoulder_yaw_motor" joint="right_shoulder_yaw" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="right_elbow_motor" joint="right_elbow" gear="1" ctrllimited="true" ctrlrange="-60 60"/>
    <motor name="neck_yaw_motor" joint="neck_yaw" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="neck_pitch_motor" joint="neck_pitch" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
  </actuator>
  <keyframe>
    <key name="stand" qpos="-0.021813 0 0.89359 1 0 0 0 0 0 -0.380558 0.7 -0.319442 0 0 0 -0.380558 0.7 -0.319442 0 0 0 0.05 0.15 0 -0.4 0.05 -0.15 0 -0.4 0 0"/>
    <key name="zero" qpos="0 0 0.94 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
