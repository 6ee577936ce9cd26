# Multi-contact: the right hand leans on a board inclined by 30 deg in front of the robot while
# the left foot steps forward onto a 0.1 m platform; then the hand lets go. Mocca humanoid.
robot: ../robots/humanoid.yaml
duration_s: 6.0
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 2, position_m: [0, 0.1, 0]}
      - {start_s: 3, end_s: 6, position_m: [0.35, 0.1, 0.1]}
  - name: right_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 6, position_m: [0, -0.1, 0]}
  - name: right_hand
    type: point
    friction: 0.6
    contacts:
      - {start_s: 1, end_s: 4.5, position_m: [0.55, -0.3, 0.9], rpy_rad: [0, -0.5236, 0]}
