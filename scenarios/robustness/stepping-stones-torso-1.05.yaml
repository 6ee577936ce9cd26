# Robustness case 'torso-1.05' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# the controller's torso body 5 % heavier than the simulated robot's.
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-torso-1.05
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  controller_body_mass_scale: {torso: 1.05}
