# PAL Robotics TALOS, full model: nv = 50, 32 motors, 12 passive gripper finger joints tied by
# equality constraints. For checking that model loading copes with passive joints; control the
# reduced model (talos.yaml).
name: talos_full
model: ../../shared/robots/talos/scene_motor.xml
simulation_model: ../../shared/robots/talos/talos_motor.xml
base: base_link
feet:
  - name: left_foot
    body: leg_left_6_link
    offset: [-0.005, 0.0, -0.106]
    half_extents: [0.10, 0.06]
  - name: right_foot
    body: leg_right_6_link
    offset: [-0.005, 0.0, -0.106]
    half_extents: [0.10, 0.06]
