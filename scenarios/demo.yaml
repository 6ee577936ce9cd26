# The main demo: the shipped humanoid stands for 5 s under the whole-body controller (the
# default hierarchy, controllers/default.yaml) while a 12 N·s push (120 N for 0.1 s, forward, at
# the pelvis) hits it at t = 2 s.
name: demo
robot: ../robots/humanoid.yaml
duration_s: 5.0
world:
  ground: true
  friction: 1.0
  pushes:
    - body: pelvis
      point_m: [0.0, 0.0, 0.0]
      direction: [1.0, 0.0, 0.0]
      shape: rectangular
      peak_n: 120.0
      start_s: 2.0
      duration_s: 0.1
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  fps: 30
  width: 800
  height: 600
  distance_m: 3.0
  azimuth_rad: 2.4
  elevation_rad: -0.3
