# Robustness case 'stone-tilt' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# the stone under right_foot's contact 2 (0.9, -0.12, 0.18), rolled 20 deg 5 deg steeper (about its own tilt axis).
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-stone-tilt
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  stones:
    - {contact: {effector: right_foot, index: 2}, tilt_rad: 0.0873}
