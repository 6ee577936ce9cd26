# Robustness case 'com-side' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# the simulated robot starts with its CoM 1 cm to the left of the nominal posture's (soles in place).
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-com-side
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  initial: {com_offset_m: [0.0, 0.01, 0.0]}
