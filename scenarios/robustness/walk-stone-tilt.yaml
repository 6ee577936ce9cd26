# Robustness case 'stone-tilt' of the flat walk (plans/walk-upright.yaml) on the humanoid (issue 19 item 9):
# a tile under right_foot's contact 2 (0.75, -0.1, 0) pitched 5 deg about y (toes down), raised 1.3 cm so that
# its low (front) edge is at the ground: the foot lands on a 5 deg slope instead of the flat ground.
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: walk-stone-tilt
robot: ../../robots/humanoid.yaml
plan: ../../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  stones:
    - {contact: {effector: right_foot, index: 2}, height_m: 0.013, tilt_rad: 0.0873, tilt_axis: [0, 1, 0]}
