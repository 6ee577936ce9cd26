# A flat walk of 10 steps (0.25 m apart) in 30 s for the mocca humanoid: 2 s of double support,
# then per step 1.0 s of single support and 1.6 s of double support, ending at rest.
# walk-upright.yaml: the same steps at the humanoid's standing CoM height. robots/humanoid.yaml's
# nominal_com_height_m (0.80 m) is 0.125 m below the CoM of its nominal posture (0.925 m): planned
# from it the robot first crouches by 12 cm and walks with joints at their torque limits
# (max torque ratio 1.0, stance CoP 0.1 mm outside the sole). 0.90 m: knees slightly bent.
robot: ../robots/humanoid.yaml
duration_s: 30.0
nominal_com_height_m: 0.90
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 4.6, position_m: [0, 0.1, 0]}
      - {start_s: 5.6, end_s: 9.8, position_m: [0.5, 0.1, 0]}
      - {start_s: 10.8, end_s: 15, position_m: [1, 0.1, 0]}
      - {start_s: 16, end_s: 20.2, position_m: [1.5, 0.1, 0]}
      - {start_s: 21.2, end_s: 25.4, position_m: [2, 0.1, 0]}
      - {start_s: 26.4, end_s: 30, position_m: [2.5, 0.1, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 2, position_m: [0, -0.1, 0]}
      - {start_s: 3, end_s: 7.2, position_m: [0.25, -0.1, 0]}
      - {start_s: 8.2, end_s: 12.4, position_m: [0.75, -0.1, 0]}
      - {start_s: 13.4, end_s: 17.6, position_m: [1.25, -0.1, 0]}
      - {start_s: 18.6, end_s: 22.8, position_m: [1.75, -0.1, 0]}
      - {start_s: 23.8, end_s: 30, position_m: [2.25, -0.1, 0]}
