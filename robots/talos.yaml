# PAL Robotics TALOS, reduced model (grippers welded): nv = 36, 30 torque motors, 94.0 kg.
# Read from the team's shared folder beside the project (never copied into it).
name: talos
model: ../../shared/robots/talos/scene_reduced_motor.xml
simulation_model: ../../shared/robots/talos/talos_reduced_motor.xml
base: base_link
feet:
  - name: left_foot
    site: left_sole
    half_extents: [0.10, 0.06]
    friction: 0.8
  - name: right_foot
    site: right_sole
    half_extents: [0.10, 0.06]
    friction: 0.8
point_contacts:
  - name: left_hand
    site: left_palm
  - name: right_hand
    site: right_palm
nominal_posture:
  keyframe: stand
planning:
  max_contact_distance_m: 1.1
  nominal_com_height_m: 0.87
