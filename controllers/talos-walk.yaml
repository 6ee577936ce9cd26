# default.yaml with 4x the swing-foot stiffness, for TALOS following a plan (scenarios/walk-talos,
# stepping-stones-talos). TALOS's MJCF gives every joint frictionloss 1 N·m and damping
# 1 N·m·s/rad, which the controller does not model: at kp 400 the light swing foot sticks and
# lands 0.06 rad off in roll on flat ground, 0.19 rad on the first 10°-rolled stone (a stumble).
# kp 1600: 0.03 rad on flat ground, 8 of 10 stepping-stone contacts reached (kp 2500: 6).
# The default hierarchy: ordered so that no level is dead (every level keeps freedom to act on).
#   1 Newton–Euler; 2 contacts, wrench cones, torque and joint limits;
#   3 linear momentum rate + swing foot + base orientation;
#   4 angular momentum rate + posture (weighted against each other); 5 force regularisation.
# The angular-momentum rows sit with the posture rather than at level 3. At level 3 they take the
# arms' freedom away from the posture (κ̇ = −Kκ κ only damps κ, nothing restores the arms): on
# TALOS, 10 s of quiet standing then let the arms drift by 0.19 rad after 4 s and the CoM by
# 6.7 mm. Weighted against the posture, the same run keeps the CoM within 0.07 mm.
name: talos-walk
contacts: [left_foot, right_foot]
momentum_feedback:
  kp_com: [40.0, 40.0, 40.0]     # CoM stiffness [1/s²]
  kd_com: [12.0, 12.0, 12.0]     # linear momentum damping [1/s]
  kd_kappa: [4.0, 4.0, 4.0]      # angular momentum damping [1/s]
levels:
  - name: dynamics
    tasks:
      - type: newton_euler
  - name: contacts_and_limits
    tasks:
      - type: contact
        kp: 40.0
        kd: 12.0
      - type: wrench_cone
        facets: 4
      - type: torque_limits
      - type: joint_limits
        max_deceleration: 20.0
  - name: momentum
    tasks:
      - type: momentum
        weight: 1.0
        axis_weights: [1, 1, 1, 0, 0, 0]
      - type: swing_foot
        weight: 1.0
        kp: 1600.0
        kd: 80.0
      - type: base_orientation
        weight: 1.0
        kp: 100.0
        kd: 20.0
  - name: posture
    tasks:
      - type: momentum
        weight: 1.0
        axis_weights: [0, 0, 0, 1, 1, 1]
      - type: posture
        kp: 50.0
        kd: 14.0
  - name: force_regularisation
    tasks:
      - type: force_regularisation
        weight: 1.0
