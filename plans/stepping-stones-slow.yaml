# The paper's stepping-stone climb for the mocca humanoid: 8 stones, each 0.3 m further and
# 0.06 m higher, tilted by up to 20 deg in roll and pitch; 1.1 s single support, 0.5 s double
# support per step: plans/stepping-stones.yaml slowed down for closed-loop execution
# (scenarios/stepping-stones.yaml): its 0.7 s single support asked for 0.6 m swings at 25-35 m/s² that the swing foot could not track,
# 11 cm behind after 0.3 s). The wrench-rate weights are 100x the defaults: with them the plan's
# angular-momentum rate no longer rings from knot to knot (±100 N·m peaks, down to ±40), which
# the whole-body controller otherwise tracks with the arms and torso.
robot: ../robots/humanoid.yaml
duration_s: 15
nominal_com_height_m: 0.90
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 2.8, position_m: [0, 0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 3.9, end_s: 6, position_m: [0.6, 0.12, 0.12], rpy_rad: [-0.2618, 0.2094, 0]}
      - {start_s: 7.1, end_s: 9.2, position_m: [1.2, 0.12, 0.24], rpy_rad: [-0.2094, -0.2618, 0]}
      - {start_s: 10.3, end_s: 12.4, position_m: [1.8, 0.12, 0.36], rpy_rad: [-0.3491, -0.1745, 0]}
      - {start_s: 13.5, end_s: 15, position_m: [2.4, 0.12, 0.48], rpy_rad: [-0.1745, -0.08727, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.2, position_m: [0, -0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 2.3, end_s: 4.4, position_m: [0.3, -0.12, 0.06], rpy_rad: [0.1745, -0.1396, 0]}
      - {start_s: 5.5, end_s: 7.6, position_m: [0.9, -0.12, 0.18], rpy_rad: [0.3491, 0.08727, 0]}
      - {start_s: 8.7, end_s: 10.8, position_m: [1.5, -0.12, 0.3], rpy_rad: [0.1396, 0.3491, 0]}
      - {start_s: 11.9, end_s: 15, position_m: [2.1, -0.12, 0.42], rpy_rad: [0.2618, 0.1745, 0]}
planner:
  weights: {force_rate: 1.0e-3, torque_rate: 1.0e-1}
