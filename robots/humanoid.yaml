# The mocca humanoid: the project's own 24-DoF torque-controlled humanoid (73.6 kg), the default
# robot of the demo and the tests. Model: models/humanoid/humanoid.xml.
name: mocca_humanoid
model: ../models/humanoid/humanoid.xml
base: pelvis
feet:
  - name: left_foot
    site: left_sole
    half_extents: [0.11, 0.06]
    friction: 0.8
  - name: right_foot
    site: right_sole
    half_extents: [0.11, 0.06]
    friction: 0.8
point_contacts:
  - name: left_hand
    site: left_hand
  - name: right_hand
    site: right_hand
nominal_posture:
  keyframe: stand
planning:
  max_contact_distance_m: 1.0
  nominal_com_height_m: 0.80
