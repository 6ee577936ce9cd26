# Robustness case 'push-forward' of the stepping stones (plans/stepping-stones-slow.yaml) on the humanoid (issue 19 item 9):
# a pelvis push forward of 30 % of the stance sole's capture-point bound, mid single support 6.6-7.7 s (the 0.1 s push centred at 7.15 s) (stance: right foot on its stone at (0.9, -0.12, 0.18)).
# Run the set: scripts/robustness.py (docs/scenario.md "Perturbations").
name: stepping-stones-push-forward
robot: ../../robots/humanoid.yaml
plan: ../../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../../controllers/default.yaml
perturbations:
  pushes:
    - {body: base, direction: [1, 0, 0], shape: half_sine, start_s: 7.10, duration_s: 0.1, capture_bound_fraction: 0.3}
