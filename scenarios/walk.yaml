# Walk the flat plan plans/walk-upright.yaml (10 steps of 0.25 m, 1 s single support) on the humanoid:
# planner (from the robot's initial state) → momentum feedback → whole-body controller.
name: walk
robot: ../robots/humanoid.yaml
plan: ../plans/walk-upright.yaml
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
