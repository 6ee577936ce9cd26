# Climb the stepping stones of plans/stepping-stones-slow.yaml (8 stones rising 0.48 m, tilted up to 20 deg:
# 20 deg in pitch, rolls up to 10 deg); the stones come from the plan on the humanoid:
# planner (from the robot's initial state) → momentum feedback → whole-body controller.
name: stepping-stones
robot: ../robots/humanoid.yaml
plan: ../plans/stepping-stones-slow.yaml
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
