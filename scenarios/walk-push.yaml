# scenarios/walk.yaml with a 30 ms pelvis push in the middle of the first single support (the
# right foot swings over [2.0, 3.0] s of plans/walk-upright.yaml: the push at 2.5 s), for
# `mocca push-sweep scenarios/walk-push.yaml --directions 4` (bench/RESULTS.md "re-planning").
name: walk-push
robot: ../robots/humanoid.yaml
plan: ../plans/walk-upright.yaml
world:
  pushes:
    - {body: base, direction: [1.0, 0.0, 0.0], shape: rectangular, peak_n: 200.0, start_s: 2.5, duration_s: 0.03}
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
