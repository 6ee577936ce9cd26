# Robustness case 'stone-tilt' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# the stone under right_foot's contact 1 (0.3, -0.12, 0.06), pitched 10 deg and rolled 10 deg inward (14.1 deg),
# 5 deg steeper (19.1 deg, about its own tilt axis): standing on it needs |f_t|/f_z >= tan 19.1 deg = 0.35.
# Not right_foot's contact 2 (pitched 17 deg, rolled 10 deg: 19.65 deg): 5 deg steeper it is 24.65 deg and
# needs 0.459 along its steepest direction (29.6 deg from the sole's x axis), beyond the controller's friction
# pyramid there (0.8 mu = 0.56, 4 facets inscribed: 0.396 along the sole's axes, 0.455 in that direction);
# docs/scenario.md "The robustness set".
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-stone-tilt
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  stones:
    - {contact: {effector: right_foot, index: 1}, tilt_rad: 0.0873}
