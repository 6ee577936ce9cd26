# The paper's stepping-stone climb for the mocca humanoid: 8 stones, each 0.3 m further and
# 0.06 m higher, tilted by up to 20 deg in roll and pitch; 0.7 s single support, 0.4 s double
# support per step.
robot: ../robots/humanoid.yaml
duration_s: 11.1
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 2.3, position_m: [0, 0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 3, end_s: 4.5, position_m: [0.6, 0.12, 0.12], rpy_rad: [-0.2618, 0.2094, 0]}
      - {start_s: 5.2, end_s: 6.7, position_m: [1.2, 0.12, 0.24], rpy_rad: [-0.2094, -0.2618, 0]}
      - {start_s: 7.4, end_s: 8.9, position_m: [1.8, 0.12, 0.36], rpy_rad: [-0.3491, -0.1745, 0]}
      - {start_s: 9.6, end_s: 11.1, position_m: [2.4, 0.12, 0.48], rpy_rad: [-0.1745, -0.08727, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.2, position_m: [0, -0.12, 0], rpy_rad: [0, 0, 0]}
      - {start_s: 1.9, end_s: 3.4, position_m: [0.3, -0.12, 0.06], rpy_rad: [0.1745, -0.1396, 0]}
      - {start_s: 4.1, end_s: 5.6, position_m: [0.9, -0.12, 0.18], rpy_rad: [0.3491, 0.08727, 0]}
      - {start_s: 6.3, end_s: 7.8, position_m: [1.5, -0.12, 0.3], rpy_rad: [0.1396, 0.3491, 0]}
      - {start_s: 8.5, end_s: 11.1, position_m: [2.1, -0.12, 0.42], rpy_rad: [0.2618, 0.1745, 0]}
