# scenarios/walk.yaml with the time-varying LQR momentum feedback (controllers/lqr.yaml).
# planner (from the robot's initial state) → momentum feedback → whole-body controller.
name: walk-lqr
robot: ../robots/humanoid.yaml
plan: ../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../controllers/lqr.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
