# Robustness case 'mass-1.05' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# the controller's model masses x1.05 of the simulated robot's.
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-mass-1.05
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  controller_mass_scale: 1.05
