# mocca light: the project's second own humanoid (30.0 kg, 24 torque motors, a waist with yaw and
# pitch), hard to control on purpose: weak hip-roll motors (16 N·m; holding the CoM over one sole
# centre needs 22.4 N·m) and ankle torques limited to half of what the sole could carry
# (pitch 11 N·m, roll 6 N·m). Model: models/light/light.xml (README.md there has the numbers).
name: mocca_light
model: ../models/light/light.xml
base: pelvis
feet:
  - name: left_foot
    site: left_sole
    half_extents: [0.08, 0.045]
    friction: 0.8
  - name: right_foot
    site: right_sole
    half_extents: [0.08, 0.045]
    friction: 0.8
point_contacts:
  - name: left_hand
    site: left_hand
  - name: right_hand
    site: right_hand
nominal_posture:
  keyframe: stand
planning:
  max_contact_distance_m: 0.72
  nominal_com_height_m: 0.59
