# scenarios/walk-talos.yaml with re-planning (as scenarios/walk-replan.yaml: touchdown, lift-off,
# 1 Hz and a 0.03 m/s CoM-velocity error; Δ = 50 ms). The closed loop's real-time bench with
# re-planning (bench/RESULTS.md).
name: walk-talos-replan
robot: ../robots/talos.yaml
plan: ../plans/walk-talos.yaml
replan:
  rate_hz: 1.0
  delay_s: 0.05
  error_velocity_mps: 0.03
world:
  integrator: euler
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
