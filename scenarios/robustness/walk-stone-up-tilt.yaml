# Robustness case 'stone-up-tilt' of the flat walk (plans/walk-upright.yaml) on the humanoid (issue 19 item 9):
# a tile under right_foot's contact 2 2 cm high and pitched 5 deg about y.
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: walk-stone-up-tilt
robot: ../../robots/humanoid.yaml
plan: ../../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  stones:
    - {contact: {effector: right_foot, index: 2}, height_m: 0.02, tilt_rad: 0.0873, tilt_axis: [0, 1, 0]}
