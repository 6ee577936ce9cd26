# Double support, 10 s, no disturbance, under the whole-body controller (default hierarchy).
name: balance-talos
robot: ../robots/talos.yaml
duration_s: 10.0
controller:
  type: wbc
  description: ../controllers/default.yaml
