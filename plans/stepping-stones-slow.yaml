# The paper's stepping-stone climb for the mocca humanoid: 8 stones, each 0.3 m further and
# 0.06 m higher (0.48 m in all), tilted by up to 20 deg; 1.1 s single support, 0.7 s double
# support per step. It is plans/stepping-stones.yaml slowed down for closed-loop execution
# (scenarios/stepping-stones.yaml). With that plan's 0.7 s single support, the swing foot had to
# make 0.6 m swings at 25-35 m/s² and could not track them (11 cm behind after 0.3 s).
# The tilts: 20° in pitch (toes down: 0.3491 rad), rolls at most 10° (0.1745 rad), each roll
# towards the robot's midline, so the combined tilt is at most 19.7° (roll 10° with pitch 17°).
# The humanoid's ankle roll (±0.45 rad) decides this. On a stone the stance leg leans inwards and the
# swing or trailing leg outwards by 0.15-0.2 rad, so the ankle roll is |stone roll| + 0.15-0.2.
# With the earlier 15-20° rolls (outward) the ankle roll reached its limit in every swing and
# lift-off. The robot fell at 8.2 s with 6 of 10 contacts. Flipping those rolls inward
# fell at 13.7 s. With 15° inward rolls the run reaches all 10 contacts, but the stance ankle holds
# its limit and the CoP margin is 0.06 mm (needs ≥ 5 mm). Toes-down pitch is used because the
# ankle pitch has room that way (plantarflexion to 0.8 rad); toes-up pitch adds to the swing's
# dorsiflexion at lift-off (models/humanoid/README.md, "Ankle ranges"). The 0.7 s double support
# (was 0.5 s) brings the CoM error from 2.5 cm to 8 mm.
# The wrench-rate weights are 100x the defaults. With them the plan's angular-momentum rate no longer
# rings from knot to knot (±100 N·m peaks, down to ±40); the whole-body controller would otherwise
# track that ringing with the arms and torso.
robot: ../robots/humanoid.yaml
duration_s: 16.4
nominal_com_height_m: 0.90
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 3, position_m: [0, 0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 4.1, end_s: 6.6, position_m: [0.6, 0.12, 0.12], rpy_rad: [0, 0.3491, 0]}
      - {start_s: 7.7, end_s: 10.2, position_m: [1.2, 0.12, 0.24], rpy_rad: [0.1745, 0.1745, 0]}
      - {start_s: 11.3, end_s: 13.8, position_m: [1.8, 0.12, 0.36], rpy_rad: [0.1745, 0.2967, 0]}
      - {start_s: 14.9, end_s: 16.4, position_m: [2.4, 0.12, 0.48], rpy_rad: [0.0873, 0.0873, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.2, position_m: [0, -0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 2.3, end_s: 4.8, position_m: [0.3, -0.12, 0.06], rpy_rad: [-0.1745, 0.1745, 0]}
      - {start_s: 5.9, end_s: 8.4, position_m: [0.9, -0.12, 0.18], rpy_rad: [-0.1745, 0.2967, 0]}
      - {start_s: 9.5, end_s: 12, position_m: [1.5, -0.12, 0.3], rpy_rad: [0, 0.3491, 0]}
      - {start_s: 13.1, end_s: 16.4, position_m: [2.1, -0.12, 0.42], rpy_rad: [-0.1396, 0.1745, 0]}
planner:
  weights: {force_rate: 1.0e-3, torque_rate: 1.0e-1}
