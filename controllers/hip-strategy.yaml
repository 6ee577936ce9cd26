# EXPERIMENTAL, not a default (issue 21 item 5; docs/controller.md "Angular momentum with a
# posture return"). default.yaml with the angular-momentum rows at level 3, next to l̇ (axis
# weights 0.3): a push that the ankle cannot take is traded against the CoM error through angular
# momentum (the hip strategy). The rows' target returns the upper body to its posture
# (posture_return k_r = 25 1/s², posture_return_damping d_r = 6 1/s: κ̇ = −Kκ κ +
# A_κ,free (k_r Δq − d_r v)) and leaves the swing leg's momentum to the motion layer
# (swing_damping = kd_kappa = 4 1/s); the swing foot weighs 10 (else the ±y shocks move it by
# 11–22 mm). Measured (2026-12-25, branch light2): with SingleLegParams::kLeanTorqueFraction at
# 0.3 instead of 0.7 (a scratch change) single-leg-light passes every criterion, and so do 18 of
# the other 23 shipped scenarios; push-talos (0.135 rad, arm_left_2_joint), rolling-platform,
# rolling-platform-light, tilting-platform, tilting-platform-light (0.11–0.17 rad, a shoulder
# roll) fail their posture criterion and stepping-stones-talos its plan's stance CoP margin
# (−0.04 mm at 11 ms). k_r 50, d_r 12 fixes push-talos but fails 10 (push, push-light, demo,
# single-leg-talos on posture too). With the lean at 0.7 single-leg-light still falls (11.38 s).
# Hence not in default.yaml.
name: hip-strategy
contacts: [left_foot, right_foot]
momentum_feedback:
  kp_com: [40.0, 40.0, 40.0]     # CoM stiffness [1/s²]
  kd_com: [12.0, 12.0, 12.0]     # linear momentum damping [1/s]
  kd_kappa: [4.0, 4.0, 4.0]      # angular momentum damping [1/s]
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
        axis_weights: [1, 1, 1, 0.3, 0.3, 0.3]
        posture_return: 25
        posture_return_damping: 6
        swing_damping: 4
      - type: swing_foot
        weight: 10.0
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
