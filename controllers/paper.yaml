# The paper's order: momentum + swing foot + low-weight posture share level 3, so the posture
# takes every remaining degree of freedom and levels 4 (base orientation) and 5 (force
# regularisation) are dead: the controller's report shows their zero freedom.
name: paper
contacts: [left_foot, right_foot]
momentum_feedback:
  kp_com: [40.0, 40.0, 40.0]
  kd_com: [12.0, 12.0, 12.0]
  kd_kappa: [4.0, 4.0, 4.0]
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
      - type: torque_limits
      - type: joint_limits
  - name: momentum_swing_posture
    tasks:
      - type: momentum
        weight: 1.0
      - type: swing_foot
        weight: 1.0
        kp: 400.0
        kd: 40.0
      - type: posture
        weight: 0.001
        kp: 50.0
        kd: 14.0
  - name: base_orientation
    tasks:
      - type: base_orientation
        kp: 100.0
        kd: 20.0
  - name: force_regularisation
    tasks:
      - type: force_regularisation
