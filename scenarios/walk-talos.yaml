# Walk the flat plan plans/walk-talos.yaml (10 steps of 0.25 m, 1 s single support) on the talos:
# planner (from the robot's initial state) → momentum feedback → whole-body controller, on
# controllers/default.yaml like every robot (its joint-friction compensation pays TALOS's 1 N·m
# frictionloss, which left the light swing foot stuck 0.095 rad off: docs/controller.md).
name: walk-talos
robot: ../robots/talos.yaml
plan: ../plans/walk-talos.yaml
world:
  integrator: euler
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.5
  azimuth_rad: 2.0
  elevation_rad: -0.3
