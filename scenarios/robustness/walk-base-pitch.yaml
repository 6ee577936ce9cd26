# Robustness case 'base-pitch' of the flat walk (plans/walk-upright.yaml) on the humanoid (issue 19 item 9):
# the simulated robot starts with its base pitched 0.05 rad forward (soles in place, the base origin where it was).
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: walk-base-pitch
robot: ../../robots/humanoid.yaml
plan: ../../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  initial: {base_pitch_rad: 0.05}
