# The default hierarchy: ordered so that no level is dead (every level keeps freedom to act on).
#   1 Newton–Euler; 2 contacts, wrench cones, torque and joint limits;
#   3 linear momentum rate + swing foot + base orientation;
#   4 angular momentum rate + posture (weighted against each other); 5 force regularisation.
# The angular-momentum rows sit with the posture rather than at level 3. At level 3 they take the
# arms' freedom away from the posture (κ̇ = −Kκ κ only damps κ, nothing restores the arms): on
# TALOS, 10 s of quiet standing then let the arms drift by 0.19 rad after 4 s and the CoM by
# 6.7 mm. Weighted against the posture, the same run keeps the CoM within 0.07 mm.
# The weights at level 4 compare κ̇ rows [N·m] with posture rows [rad/s²]: a body of inertia I
# moving by q̈ costs (I q̈)² in the κ̇ rows, and κ̇ = −Kκ κ only damps. At weight 1 with kp 50,
# after push-talos's 20 N·s push TALOS's torso_2_joint stayed at 0.117 rad (its posture command
# below the joint's 2 N·m dry friction); on one leg the humanoid's torso swung ±0.2 rad with the
# swing leg. The κ̇ rows at 0.3 and the posture at kp 100 (kd 20, critically damped) let the
# upper body return: push-talos 0.117 → 0.029 rad, the CoM excursions unchanged
# (docs/controller.md, "The weights of level 4").
# joint_friction: the model's dry friction (MJCF frictionloss; TALOS 1 N·m a joint) paid as a
# feed-forward in the direction v + T v̇ the solution moves each joint (docs/controller.md "Joint
# friction"); nothing on a model without frictionloss. Without it TALOS's light swing foot sticks
# and lands 0.095 rad off.
name: default
contacts: [left_foot, right_foot]
momentum_feedback:
  kp_com: [40.0, 40.0, 40.0]     # CoM stiffness [1/s²]
  kd_com: [12.0, 12.0, 12.0]     # linear momentum damping [1/s]
  kd_kappa: [4.0, 4.0, 4.0]      # angular momentum damping [1/s]
  # l̇_xy bounded so that its ZMP stays 20 mm inside the soles' support polygon (docs/controller.md
  # "The CoP bound"): the humanoid's weakest push direction 0.438 → 0.844 of the capture-point bound.
  cop_bound: true
  cop_bound_margin_m: 0.02
  # ... unless the capture point is nearer the edge than that: then the shrink leaves 5 mm beyond
  # it, down to 5 mm from the edge (feedback::captureMargin; "The capture margin"): single support
  # 0.672 → 0.875 (humanoid), 0.703 → 0.906 (TALOS).
  cop_bound_min_margin_m: 0.005
  # In double support the polygon is what the soles' ankle torque limits allow at the rate's
  # normal force (a sole alone keeps its corners: there the hip strategy may take the CMP beyond
  # the CoP; docs/controller.md "The torque-limited CoP bound"): the light robot's sideways
  # 0.547 → 0.656; nothing binds on the humanoid or TALOS (their runs bit for bit).
  cop_bound_torque_limits: true
joint_friction:
  compensate: true
  lookahead_s: 0.05              # T [s]
  velocity_scale: 0.1            # v_s [rad/s]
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
        axis_weights: [0, 0, 0, 0.3, 0.3, 0.3]
      - type: posture
        kp: 100.0
        kd: 20.0
        # No rows for the joints of a leg whose sole is in contact or swinging (its task fixes them;
        # their errors leaned the torso to its limit in every swing: docs/controller.md).
        skip_constrained_chains: true
  - name: force_regularisation
    tasks:
      - type: force_regularisation
        weight: 1.0
        load_weighting: true
