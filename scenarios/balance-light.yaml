# Double support, 10 s, no disturbance, under the whole-body controller (default hierarchy).
name: balance-light
robot: ../robots/light.yaml
duration_s: 10.0
controller:
  type: wbc
  description: ../controllers/default.yaml
