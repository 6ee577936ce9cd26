# Robustness case 'push-forward' of the flat walk (plans/walk-upright.yaml) on the humanoid (issue 19 item 9):
# a pelvis push forward of 30 % of the stance sole's capture-point bound, mid single support 4.6-5.6 s (stance: right foot at y = -0.1 m).
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: walk-push-forward
robot: ../../robots/humanoid.yaml
plan: ../../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  pushes:
    - {body: base, direction: [1, 0, 0], shape: half_sine, start_s: 5.05, duration_s: 0.1, capture_bound_fraction: 0.3}
