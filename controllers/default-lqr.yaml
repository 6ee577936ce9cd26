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
# The stationary LQR (docs/controller.md "Momentum feedback") in place of default.yaml's momentum
# PD; everything else is default.yaml's. One cost per unit mass for every robot, by Bryson's rule
# (weight = 1 / acceptable value², README "PD vs LQR"):
#   r: 5 cm (about the sole's half-width) → 400 1/m²;
#   l/m: 0.175 m/s (5 cm of capture-point margin × ω₀ = √(g/0.8 m) = 3.5 1/s) → 33 s²/m²;
#   κ/m: 0.18 m²/s → 30 s²/m⁴. Not Bryson's 0.1 m²/s (100): the κ̇ rows sit at level 4, traded
#     against the posture, so the κ̇ the LQR asks for is not realised (stepping stones, humanoid:
#     realised − desired κ̇_y ≈ +80 N·m at each trailing-foot lift-off, with PD too), while its
#     sole forces are (level 3). At 100 the LQR answered the resulting κ error (3.4 N·m·s) with
#     +9.5 N of forward sole force per N·m·s, which, with κ̇ not following, moved the stance CoP
#     back by h/f_z ≈ 1.1 mm per N, onto the heel bound at every lift-off (CoP margin 0.2 mm).
#     At 30 that gain is −3.9 N per N·m·s and the margin 12.6 mm, like the PD's 12.2 mm (with
#     the posture's skip_constrained_chains below: 27 mm; at 100 then 21 mm; docs/controller.md
#     "The angular-momentum weight");
#   f/m tangential: 4 m/s² (half the friction limit μ g, μ = 0.8) → 0.0625 s⁴/m²;
#   f/m normal: 4.9 m/s² (half the weight) → 0.042 s⁴/m²;
#   τ/m: 0.5 m²/s² (the CoP 5 cm off the sole centre under the full weight) → 4 s⁴/m⁴;
#   T/m, the total moment about the CoM (≈ κ̇/m): 0.71 m²/s² (52 N·m on the humanoid) → 2 s⁴/m⁴,
#     the dearest κ̇ with which every stance set of the shipped plans keeps its closed-loop poles
#     at Re ≤ −2 s⁻¹ (issue 20's bound: −2.04 s⁻¹; 3 gives −1.91, 4 −1.80; 0 −2.41).
#     With the κ̇ rows at level 4 the body does not give the κ̇ that a sole force's moment asks
#     of it for free: at 0 (κ̇ priced only through the sole wrenches) the LQR answered a sideways
#     push on one foot (single-leg, 10 s) with l̇_y = +216 N and κ̇_x = +183 N·m (≈ h·F_y), the
#     body delivered ~30 N·m less κ̇_x for 0.2 s, the sole torque made up the rest, and the stance
#     CoP sat on the sole's edge (foot rotation 0.059 rad); on TALOS's stepping stones the start
#     settle (κ_x −0.7 N·m·s from the soles' landing) got κ̇_x +27 N·m, 20 N·m of it not
#     delivered, and both CoPs stayed on the sole edge until 11 ms. docs/controller.md "The price
#     of κ̇".
momentum_feedback:
  type: lqr
  # The CoP bound on the whole feedback term (rate and preferred wrenches scaled by one α;
  # docs/controller.md "The CoP bound for the LQR"): the weakest push direction of
  # push-sweep --directions 8 --bisections 7 goes 0.41 → 0.81 of the capture-point bound on
  # TALOS and 0.50 → 0.83 on the humanoid (fore-aft on the humanoid 1.44 → 0.88).
  cop_bound: true
  cop_bound_margin_m: 0.02
  # ... unless the capture point is nearer the edge (feedback::captureMargin, as in default.yaml).
  cop_bound_min_margin_m: 0.005
  # ... and in double support the ankles' torque-limited polygon (as in default.yaml).
  cop_bound_torque_limits: true
  lqr:
    q_com: [400.0, 400.0, 400.0]
    q_com_velocity: [33.0, 33.0, 33.0]
    q_angular: [30.0, 30.0, 30.0]
    r_force: [0.0625, 0.042]
    r_torque: [4.0, 4.0]
    r_angular_rate: [2.0, 2.0, 2.0]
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
