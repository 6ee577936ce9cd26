# Robustness case 'stone-up' of the flat walk (plans/walk-upright.yaml) on the humanoid (issue 19 item 9):
# the stone under right_foot's contact 2 (0.75, -0.1, 0): on the ground, a tile is raised under it 2 cm higher than planned.
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: walk-stone-up
robot: ../../robots/humanoid.yaml
plan: ../../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  stones:
    - {contact: {effector: right_foot, index: 2}, height_m: 0.02}
