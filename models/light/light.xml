<!--
  mocca light: the project's second own humanoid, a 30 kg robot that is hard to control on purpose
  (issue 21): weak hip-roll motors, ankle torques that cannot use the whole sole, a waist with yaw
  and pitch. MJCF for MuJoCo 2.2.2, written from scratch; primitive geoms only, no meshes.

  Units: SI (m, kg, s, N, N*m), angles in radians.
  Structure: floating base "pelvis" (free joint "root"), 24 actuated hinge joints, one torque motor
  each (gear 1, ctrl in N*m, ctrllimited):
    legs  (x2): hip_yaw (z), hip_roll (x), hip_pitch (y), knee (y), ankle_pitch (y), ankle_roll (x)
    waist     : waist_yaw (z), waist_pitch (y)   (no waist roll: the torso cannot lean sideways)
    arms  (x2): shoulder_pitch (y), shoulder_roll (x), shoulder_yaw (z), elbow (y)
    neck      : neck_yaw (z), neck_pitch (y)
  Sign conventions as the mocca humanoid (x forward, y left, z up in the zero pose): positive pitch
  tilts a link's lower end backwards, so hip flexion and elbow flexion are negative, knee flexion is
  positive; positive roll on the left side is abduction; right-side roll and yaw ranges mirrored.
  qpos order: root (x y z qw qx qy qz), then left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee, left_ankle_pitch, left_ankle_roll, right_hip_yaw, right_hip_roll, right_hip_pitch, right_knee, right_ankle_pitch, right_ankle_roll, waist_yaw, waist_pitch, left_shoulder_pitch, left_shoulder_roll, left_shoulder_yaw, left_elbow, right_shoulder_pitch, right_shoulder_roll, right_shoulder_yaw, right_elbow, neck_yaw, neck_pitch.

  Masses (kg): pelvis 4.5, torso 8.9 (+ waist_yaw_link 0.5), head 1.5 (+ neck 0.2),
    per leg: hip_yaw_link 0.3, hip_roll_link 0.5, thigh 2.4, shin 1.5, ankle_link 0.15, foot 0.55,
    per arm: shoulder 0.25, shoulder_roll_link 0.25, upper_arm 0.7, forearm+hand 0.6.
    Total 30.0 kg. Inertias: solid box / cylinder / sphere of that mass and the body's geometry.
  Sizes (m): thigh 0.28, shin 0.28, ankle centre 0.06 above the sole, hips 0.14 apart,
    shoulders 0.31 apart, upper arm 0.20, forearm 0.19. Zero pose: pelvis origin at z = 0.69.
  Soles: box half-extents 0.08 x 0.045 x 0.012 (0.16 x 0.09 m footprint); sites left_sole / right_sole
    at the centre of the bottom face, axes aligned with the foot (x forward, z up). The ankle pitch
    and roll axes intersect at the ankle centre, 0.06 m straight above the sole centre.
  Collisions: every geom contype="1" conaffinity="0" (no self-collision; collides with world geoms
    that have contype="0" conaffinity="1"). Soles: condim 3, friction 1. This file has NO floor and
    no light. Sole geoms are in group 0, the rest in group 1.
  Joint limits: every joint limited="true" (autolimits is off in 2.2.2); knee 0..2.3.
  Torque limits (N*m): hip yaw 45, hip roll 16 (weak on purpose: holding the CoM over one sole
    centre with the pelvis upright needs 22.4 N*m, 1.40 x the limit; README.md), hip pitch 60,
    knee 90, ankle pitch 11 and ankle roll 6 (<= 0.5 m g times the sole's half-length 0.08 and
    half-width 0.045: 11.77 and 6.62 N*m), waist yaw 40, waist pitch 50, shoulders 20, elbows 15,
    neck 5. Damping 0.3 (legs, waist), 0.2 (arms), 0.1 (neck); armature 0.02 (legs, waist),
    0.01 (arms), 0.005 (neck); no frictionloss.
  Keyframes: "stand" (first): knees 0.70 rad, hip pitch (bisection) and ankle pitch = -(hip + knee)
    so that the torso is upright, the soles are flat with their bottom faces on z = 0 and the CoM
    is over the feet midpoint (x = y = 0); feet 0.14 m apart, arms slightly abducted and bent;
    CoM height 0.681 m. "zero": all joints 0, soles on z = 0.
  Integrator: implicit, dt = 1 ms.
  See README.md next to this file for the tables and how the model was verified.
-->
<mujoco model="mocca_light">
  <compiler angle="radian" autolimits="false"/>
  <option timestep="0.001" integrator="implicit"/>
  <size nconmax="200" njmax="1000"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <worldbody>
    <body name="pelvis" pos="0 0 0.69">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="4.5" diaginertia="0.01875 0.0111 0.02235"/>
      <geom name="pelvis_geom" type="box" pos="0 0 0" size="0.07 0.1 0.05" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
      <site name="imu" pos="0 0 0" size="0.008" rgba="0 1 0 1"/>
      <body name="left_hip_yaw_link" pos="0 0.07 -0.07">
        <inertial pos="0 0 0.02" mass="0.3" diaginertia="0.000131875 0.000131875 0.00018375"/>
        <joint name="left_hip_yaw" type="hinge" axis="0 0 1" limited="true" range="-0.4 0.6" damping="0.3" armature="0.02"/>
        <geom name="left_hip_yaw_geom" type="cylinder" pos="0 0 0.02" size="0.035 0.02" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
        <body name="left_hip_roll_link" pos="0 0 0">
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.0004 0.0005375 0.0005375"/>
          <joint name="left_hip_roll" type="hinge" axis="1 0 0" limited="true" range="-0.3 0.5" damping="0.3" armature="0.02"/>
          <geom name="left_hip_roll_geom" type="cylinder" pos="0 0 0" quat="0.707107 0 0.707107 0" size="0.04 0.045" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
          <body name="left_thigh" pos="0 0 0">
            <inertial pos="0 0 -0.12" mass="2.4" diaginertia="0.016895 0.016895 0.00243"/>
            <joint name="left_hip_pitch" type="hinge" axis="0 1 0" limited="true" range="-2 0.5" damping="0.3" armature="0.02"/>
            <geom name="left_thigh_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.24" size="0.045" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
            <geom name="left_hip_pitch_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.045 0.04" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="left_shin" pos="0 0 -0.28">
              <inertial pos="0 0 -0.11" mass="1.5" diaginertia="0.0102594 0.0102594 0.00091875"/>
              <joint name="left_knee" type="hinge" axis="0 1 0" limited="true" range="0 2.3" damping="0.3" armature="0.02"/>
              <geom name="left_knee_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.04 0.035" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
              <geom name="left_shin_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.245" size="0.035" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
              <body name="left_ankle_link" pos="0 0 -0.28">
                <inertial pos="0 0 0" mass="0.15" diaginertia="6.84375e-05 4.6875e-05 6.84375e-05"/>
                <joint name="left_ankle_pitch" type="hinge" axis="0 1 0" limited="true" range="-0.9 0.7" damping="0.3" armature="0.02"/>
                <geom name="left_ankle_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.025 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
                <body name="left_foot" pos="0 0 0">
                  <inertial pos="0 0 -0.04" mass="0.55" diaginertia="0.000444583 0.00124667 0.00154458"/>
                  <joint name="left_ankle_roll" type="hinge" axis="1 0 0" limited="true" range="-0.4 0.4" damping="0.3" armature="0.02"/>
                  <geom name="left_ankle_block" type="box" pos="0 0 -0.025" size="0.03 0.025 0.018" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="left_sole_geom" type="box" pos="0 0 -0.048" size="0.08 0.045 0.012" rgba="0.2 0.2 0.22 1" contype="1" conaffinity="0" group="0" condim="3" friction="1 0.005 0.0001"/>
                  <site name="left_sole" pos="0 0 -0.06" size="0.008" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_yaw_link" pos="0 -0.07 -0.07">
        <inertial pos="0 0 0.02" mass="0.3" diaginertia="0.000131875 0.000131875 0.00018375"/>
        <joint name="right_hip_yaw" type="hinge" axis="0 0 1" limited="true" range="-0.6 0.4" damping="0.3" armature="0.02"/>
        <geom name="right_hip_yaw_geom" type="cylinder" pos="0 0 0.02" size="0.035 0.02" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
        <body name="right_hip_roll_link" pos="0 0 0">
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.0004 0.0005375 0.0005375"/>
          <joint name="right_hip_roll" type="hinge" axis="1 0 0" limited="true" range="-0.5 0.3" damping="0.3" armature="0.02"/>
          <geom name="right_hip_roll_geom" type="cylinder" pos="0 0 0" quat="0.707107 0 0.707107 0" size="0.04 0.045" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
          <body name="right_thigh" pos="0 0 0">
            <inertial pos="0 0 -0.12" mass="2.4" diaginertia="0.016895 0.016895 0.00243"/>
            <joint name="right_hip_pitch" type="hinge" axis="0 1 0" limited="true" range="-2 0.5" damping="0.3" armature="0.02"/>
            <geom name="right_thigh_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.24" size="0.045" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
            <geom name="right_hip_pitch_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.045 0.04" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="right_shin" pos="0 0 -0.28">
              <inertial pos="0 0 -0.11" mass="1.5" diaginertia="0.0102594 0.0102594 0.00091875"/>
              <joint name="right_knee" type="hinge" axis="0 1 0" limited="true" range="0 2.3" damping="0.3" armature="0.02"/>
              <geom name="right_knee_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.04 0.035" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
              <geom name="right_shin_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.245" size="0.035" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
              <body name="right_ankle_link" pos="0 0 -0.28">
                <inertial pos="0 0 0" mass="0.15" diaginertia="6.84375e-05 4.6875e-05 6.84375e-05"/>
                <joint name="right_ankle_pitch" type="hinge" axis="0 1 0" limited="true" range="-0.9 0.7" damping="0.3" armature="0.02"/>
                <geom name="right_ankle_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.025 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
                <body name="right_foot" pos="0 0 0">
                  <inertial pos="0 0 -0.04" mass="0.55" diaginertia="0.000444583 0.00124667 0.00154458"/>
                  <joint name="right_ankle_roll" type="hinge" axis="1 0 0" limited="true" range="-0.4 0.4" damping="0.3" armature="0.02"/>
                  <geom name="right_ankle_block" type="box" pos="0 0 -0.025" size="0.03 0.025 0.018" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="right_sole_geom" type="box" pos="0 0 -0.048" size="0.08 0.045 0.012" rgba="0.2 0.2 0.22 1" contype="1" conaffinity="0" group="0" condim="3" friction="1 0.005 0.0001"/>
                  <site name="right_sole" pos="0 0 -0.06" size="0.008" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="waist_yaw_link" pos="0 0 0.06">
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.000379167 0.000379167 0.000625"/>
        <joint name="waist_yaw" type="hinge" axis="0 0 1" limited="true" range="-0.6 0.6" damping="0.3" armature="0.02"/>
        <geom name="waist_yaw_geom" type="cylinder" pos="0 0 0" size="0.05 0.02" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
        <body name="torso" pos="0 0 0.04">
          <inertial pos="0 0 0.15" mass="8.9" diaginertia="0.100867 0.0748342 0.0594075"/>
          <joint name="waist_pitch" type="hinge" axis="0 1 0" limited="true" range="-0.3 0.8" damping="0.3" armature="0.02"/>
          <geom name="torso_geom" type="box" pos="0 0 0.155" size="0.075 0.12 0.135" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
          <geom name="waist_pitch_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.045 0.06" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
          <body name="left_shoulder" pos="0 0.155 0.26">
            <inertial pos="0 0.01 0" mass="0.25" diaginertia="0.00013125 0.0001125 0.00013125"/>
            <joint name="left_shoulder_pitch" type="hinge" axis="0 1 0" limited="true" range="-3 1.2" damping="0.2" armature="0.01"/>
            <geom name="left_shoulder_geom" type="cylinder" pos="0 0.01 0" quat="0.707107 0.707107 0 0" size="0.03 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="left_shoulder_roll_link" pos="0 0 0">
              <inertial pos="0 0 -0.02" mass="0.25" diaginertia="0.0001125 0.00013125 0.00013125"/>
              <joint name="left_shoulder_roll" type="hinge" axis="1 0 0" limited="true" range="-0.3 2.8" damping="0.2" armature="0.01"/>
              <geom name="left_shoulder_roll_geom" type="cylinder" pos="0 0 -0.02" quat="0.707107 0 0.707107 0" size="0.03 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
              <body name="left_upper_arm" pos="0 0 0">
                <inertial pos="0 0 -0.1" mass="0.7" diaginertia="0.00249083 0.00249083 0.000315"/>
                <joint name="left_shoulder_yaw" type="hinge" axis="0 0 1" limited="true" range="-1.6 1.6" damping="0.2" armature="0.01"/>
                <geom name="left_upper_arm_geom" type="capsule" fromto="0 0 -0.05 0 0 -0.18" size="0.03" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
                <body name="left_forearm" pos="0 0 -0.2">
                  <inertial pos="0 0 -0.09" mass="0.6" diaginertia="0.00189875 0.00189875 0.0001875"/>
                  <joint name="left_elbow" type="hinge" axis="0 1 0" limited="true" range="-2.4 0" damping="0.2" armature="0.01"/>
                  <geom name="left_elbow_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.028 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="left_forearm_geom" type="capsule" fromto="0 0 -0.03 0 0 -0.15" size="0.025" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="left_hand_geom" type="sphere" pos="0 0 -0.19" size="0.032" rgba="0.2 0.55 0.8 1" contype="1" conaffinity="0" group="1"/>
                  <site name="left_hand" pos="0 0 -0.19" size="0.008" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
          <body name="right_shoulder" pos="0 -0.155 0.26">
            <inertial pos="0 -0.01 0" mass="0.25" diaginertia="0.00013125 0.0001125 0.00013125"/>
            <joint name="right_shoulder_pitch" type="hinge" axis="0 1 0" limited="true" range="-3 1.2" damping="0.2" armature="0.01"/>
            <geom name="right_shoulder_geom" type="cylinder" pos="0 -0.01 0" quat="0.707107 0.707107 0 0" size="0.03 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="right_shoulder_roll_link" pos="0 0 0">
              <inertial pos="0 0 -0.02" mass="0.25" diaginertia="0.0001125 0.00013125 0.00013125"/>
              <joint name="right_shoulder_roll" type="hinge" axis="1 0 0" limited="true" range="-2.8 0.3" damping="0.2" armature="0.01"/>
              <geom name="right_shoulder_roll_geom" type="cylinder" pos="0 0 -0.02" quat="0.707107 0 0.707107 0" size="0.03 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
              <body name="right_upper_arm" pos="0 0 0">
                <inertial pos="0 0 -0.1" mass="0.7" diaginertia="0.00249083 0.00249083 0.000315"/>
                <joint name="right_shoulder_yaw" type="hinge" axis="0 0 1" limited="true" range="-1.6 1.6" damping="0.2" armature="0.01"/>
                <geom name="right_upper_arm_geom" type="capsule" fromto="0 0 -0.05 0 0 -0.18" size="0.03" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
                <body name="right_forearm" pos="0 0 -0.2">
                  <inertial pos="0 0 -0.09" mass="0.6" diaginertia="0.00189875 0.00189875 0.0001875"/>
                  <joint name="right_elbow" type="hinge" axis="0 1 0" limited="true" range="-2.4 0" damping="0.2" armature="0.01"/>
                  <geom name="right_elbow_geom" type="cylinder" pos="0 0 0" quat="0.707107 0.707107 0 0" size="0.028 0.03" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="right_forearm_geom" type="capsule" fromto="0 0 -0.03 0 0 -0.15" size="0.025" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
                  <geom name="right_hand_geom" type="sphere" pos="0 0 -0.19" size="0.032" rgba="0.2 0.55 0.8 1" contype="1" conaffinity="0" group="1"/>
                  <site name="right_hand" pos="0 0 -0.19" size="0.008" rgba="1 0 0 1"/>
                </body>
              </body>
            </body>
          </body>
          <body name="neck" pos="0 0 0.30">
            <inertial pos="0 0 0.02" mass="0.2" diaginertia="4.66667e-05 4.66667e-05 4e-05"/>
            <joint name="neck_yaw" type="hinge" axis="0 0 1" limited="true" range="-1.2 1.2" damping="0.1" armature="0.005"/>
            <geom name="neck_geom" type="capsule" fromto="0 0 0 0 0 0.04" size="0.02" rgba="0.22 0.25 0.3 1" contype="1" conaffinity="0" group="1"/>
            <body name="head" pos="0 0 0.04">
              <inertial pos="0.008 0 0.075" mass="1.5" diaginertia="0.003375 0.003375 0.003375"/>
              <joint name="neck_pitch" type="hinge" axis="0 1 0" limited="true" range="-0.5 0.7" damping="0.1" armature="0.005"/>
              <geom name="head_geom" type="sphere" pos="0 0 0.075" size="0.075" rgba="0.8 0.8 0.72 1" contype="1" conaffinity="0" group="1"/>
              <geom name="visor_geom" type="box" pos="0.055 0 0.085" size="0.03 0.05 0.018" rgba="0.2 0.55 0.8 1" contype="1" conaffinity="0" group="1"/>
              <site name="head_site" pos="0 0 0.075" size="0.008" rgba="0 1 0 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="left_hip_yaw_motor" joint="left_hip_yaw" gear="1" ctrllimited="true" ctrlrange="-45 45"/>
    <motor name="left_hip_roll_motor" joint="left_hip_roll" gear="1" ctrllimited="true" ctrlrange="-16 16"/>
    <motor name="left_hip_pitch_motor" joint="left_hip_pitch" gear="1" ctrllimited="true" ctrlrange="-60 60"/>
    <motor name="left_knee_motor" joint="left_knee" gear="1" ctrllimited="true" ctrlrange="-90 90"/>
    <motor name="left_ankle_pitch_motor" joint="left_ankle_pitch" gear="1" ctrllimited="true" ctrlrange="-11 11"/>
    <motor name="left_ankle_roll_motor" joint="left_ankle_roll" gear="1" ctrllimited="true" ctrlrange="-6 6"/>
    <motor name="right_hip_yaw_motor" joint="right_hip_yaw" gear="1" ctrllimited="true" ctrlrange="-45 45"/>
    <motor name="right_hip_roll_motor" joint="right_hip_roll" gear="1" ctrllimited="true" ctrlrange="-16 16"/>
    <motor name="right_hip_pitch_motor" joint="right_hip_pitch" gear="1" ctrllimited="true" ctrlrange="-60 60"/>
    <motor name="right_knee_motor" joint="right_knee" gear="1" ctrllimited="true" ctrlrange="-90 90"/>
    <motor name="right_ankle_pitch_motor" joint="right_ankle_pitch" gear="1" ctrllimited="true" ctrlrange="-11 11"/>
    <motor name="right_ankle_roll_motor" joint="right_ankle_roll" gear="1" ctrllimited="true" ctrlrange="-6 6"/>
    <motor name="waist_yaw_motor" joint="waist_yaw" gear="1" ctrllimited="true" ctrlrange="-40 40"/>
    <motor name="waist_pitch_motor" joint="waist_pitch" gear="1" ctrllimited="true" ctrlrange="-50 50"/>
    <motor name="left_shoulder_pitch_motor" joint="left_shoulder_pitch" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="left_shoulder_roll_motor" joint="left_shoulder_roll" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="left_shoulder_yaw_motor" joint="left_shoulder_yaw" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="left_elbow_motor" joint="left_elbow" gear="1" ctrllimited="true" ctrlrange="-15 15"/>
    <motor name="right_shoulder_pitch_motor" joint="right_shoulder_pitch" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="right_shoulder_roll_motor" joint="right_shoulder_roll" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="right_shoulder_yaw_motor" joint="right_shoulder_yaw" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="right_elbow_motor" joint="right_elbow" gear="1" ctrllimited="true" ctrlrange="-15 15"/>
    <motor name="neck_yaw_motor" joint="neck_yaw" gear="1" ctrllimited="true" ctrlrange="-5 5"/>
    <motor name="neck_pitch_motor" joint="neck_pitch" gear="1" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
  <keyframe>
    <key name="stand" qpos="-0.0157771 0 0.655812 1 0 0 0 0 0 -0.379996 0.7 -0.320004 0 0 0 -0.379996 0.7 -0.320004 0 0 0 0.05 0.15 0 -0.4 0.05 -0.15 0 -0.4 0 0"/>
    <key name="zero" qpos="0 0 0.69 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
