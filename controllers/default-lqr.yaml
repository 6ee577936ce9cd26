# default.yaml with the LQR momentum feedback (mocca sim --controller controllers/default-lqr.yaml).
# The default hierarchy: ordered so that no level is dead (every level keeps freedom to act on).
#   1 Newton–Euler; 2 contacts, wrench cones, torque and joint limits;
#   3 linear momentum rate + swing foot + base orientation;
#   4 angular momentum rate + posture (weighted against each other); 5 force regularisation.
# The angular-momentum rows sit with the posture rather than at level 3. At level 3 they take the
# arms' freedom away from the posture (κ̇ = −Kκ κ only damps κ, nothing restores the arms): on
# TALOS, 10 s of quiet standing then let the arms drift by 0.19 rad after 4 s and the CoM by
# 6.7 mm. Weighted against the posture, the same run keeps the CoM within 0.07 mm.
name: default-lqr
contacts: [left_foot, right_foot]
# The stationary LQR (docs/controller.md "Momentum feedback") with its default cost, in place of
# default.yaml's momentum PD; everything else is default.yaml's.
momentum_feedback:
  type: lqr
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
        kp: 400.0
        kd: 40.0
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
