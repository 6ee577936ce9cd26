# scenarios/walk.yaml with re-planning (docs/scenario.md `replan:`): the planner re-plans the
# remainder of plans/walk-upright.yaml at every touchdown and lift-off, once a second and when the
# CoM velocity leaves the plan's by 0.03 m/s (a push), from the
# state predicted 50 ms ahead, and the new plan takes over 50 ms after the request.
name: walk-replan
robot: ../robots/humanoid.yaml
plan: ../plans/walk-upright.yaml
replan:
  rate_hz: 1.0
  delay_s: 0.05
  error_velocity_mps: 0.03
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
