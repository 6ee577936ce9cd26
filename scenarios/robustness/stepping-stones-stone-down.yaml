# Robustness case 'stone-down' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# the stone under right_foot's contact 2 (0.9, -0.12, 0.18), rolled 20 deg 2 cm lower than planned.
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-stone-down
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  stones:
    - {contact: {effector: right_foot, index: 2}, height_m: -0.02}
