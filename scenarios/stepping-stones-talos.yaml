# Climb the stepping stones of plans/stepping-stones-talos-slow.yaml (8 stones rising 0.48 m, tilted
# up to 20 deg in pitch and 17 deg in roll, within TALOS's ankle range); the stones come from the
# plan, on the talos: planner (from the robot's initial state) → momentum feedback → whole-body
# controller, on controllers/default.yaml like every robot.
name: stepping-stones-talos
robot: ../robots/talos.yaml
plan: ../plans/stepping-stones-talos-slow.yaml
world:
  integrator: euler
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
