# plans/stepping-stones-talos.yaml slowed down for closed-loop execution
# (scenarios/stepping-stones-talos.yaml), as plans/stepping-stones-slow.yaml for the humanoid:
# 1.1 s single support, 0.5 s double support, wrench-rate weights 100x the defaults.
robot: ../robots/talos.yaml
duration_s: 15
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.1, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 2.8, position_m: [0, 0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 3.9, end_s: 6, position_m: [0.6, 0.12, 0.12], rpy_rad: [-0.2618, 0.2094, 0]}
      - {start_s: 7.1, end_s: 9.2, position_m: [1.2, 0.12, 0.24], rpy_rad: [-0.2094, -0.2618, 0]}
      - {start_s: 10.3, end_s: 12.4, position_m: [1.8, 0.12, 0.36], rpy_rad: [-0.3491, -0.1745, 0]}
      - {start_s: 13.5, end_s: 15, position_m: [2.4, 0.12, 0.48], rpy_rad: [-0.1745, -0.08727, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.1, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.2, position_m: [0, -0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 2.3, end_s: 4.4, position_m: [0.3, -0.12, 0.06], rpy_rad: [0.1745, -0.1396, 0]}
      - {start_s: 5.5, end_s: 7.6, position_m: [0.9, -0.12, 0.18], rpy_rad: [0.3491, 0.08727, 0]}
      - {start_s: 8.7, end_s: 10.8, position_m: [1.5, -0.12, 0.3], rpy_rad: [0.1396, 0.3491, 0]}
      - {start_s: 11.9, end_s: 15, position_m: [2.1, -0.12, 0.42], rpy_rad: [0.2618, 0.1745, 0]}
planner:
  weights: {force_rate: 1.0e-3, torque_rate: 1.0e-1}
