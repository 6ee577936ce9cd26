# The stones of plans/stepping-stones-talos.yaml (8 stones 0.3 m apart, each 0.06 m higher:
# 0.48 m in total) with tilts TALOS's legs reach, slowed down for closed-loop execution
# (scenarios/stepping-stones-talos.yaml), as plans/stepping-stones-slow.yaml for the humanoid:
# 1.1 s single support, 0.5 s double support, wrench-rate weights 100x the defaults.
# Tilts: pitch up to 20 deg (0.3491 rad), toe down; roll up to 17 deg (0.2967 rad, 0.85 of
# stepping-stones-talos.yaml's), the surface facing the robot's midline. Why (docs/motion.md, "Plan
# following"): TALOS's ankle roll has +-30 deg; a sole's roll is about the hip roll plus the
# ankle roll, and the hip rolls by up to 0.35 rad as the pelvis moves over the other foot, so a
# stone facing outward exceeds the ankle's range in the swing (20 deg: 0.70 rad), one facing
# inward in the stance beyond 17 deg (20 deg: -0.577 rad); a toe-up stone left behind takes the
# trailing ankle to its -1.27 rad dorsiflexion limit at lift-off.
# planner.friction_fraction 0.8: the controller keeps each sole within 0.8 mu; planned with the
# full mu the stance on the 20 deg stone asked |f_x|/f_z = 0.425, beyond the controller's
# 0.8 mu / sqrt(2) = 0.396 (inscribed pyramid), and the CoM fell 3.5 cm behind the plan.
robot: ../robots/talos.yaml
duration_s: 15
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.1, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 2.8, position_m: [0, 0.085, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 3.9, end_s: 6, position_m: [0.6, 0.12, 0.12], rpy_rad: [0.2225, 0.2094, 0]}
      - {start_s: 7.1, end_s: 9.2, position_m: [1.2, 0.12, 0.24], rpy_rad: [0.178, 0.2618, 0]}
      - {start_s: 10.3, end_s: 12.4, position_m: [1.8, 0.12, 0.36], rpy_rad: [0.2967, 0.1745, 0]}
      - {start_s: 13.5, end_s: 15, position_m: [2.4, 0.12, 0.48], rpy_rad: [0.1483, 0.08727, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.1, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.2, position_m: [0, -0.085, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 2.3, end_s: 4.4, position_m: [0.3, -0.12, 0.06], rpy_rad: [-0.1483, 0.1396, 0]}
      - {start_s: 5.5, end_s: 7.6, position_m: [0.9, -0.12, 0.18], rpy_rad: [-0.2967, 0.08727, 0]}
      - {start_s: 8.7, end_s: 10.8, position_m: [1.5, -0.12, 0.3], rpy_rad: [-0.1187, 0.3491, 0]}
      - {start_s: 11.9, end_s: 15, position_m: [2.1, -0.12, 0.42], rpy_rad: [-0.2225, 0.1745, 0]}
planner:
  friction_fraction: 0.8   # plan within the plan follower's cone (0.8 mu: docs/motion.md)
  weights: {force_rate: 1.0e-3, torque_rate: 1.0e-1}
