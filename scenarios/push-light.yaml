# Double support under the whole-body controller; a 100 ms rectangular push at the pelvis.
# `mocca push-sweep` (see docs/scenario.md) runs this scenario from 8 directions and bisects the
# largest impulse survived.
name: push-light
robot: ../robots/light.yaml
duration_s: 4.0
world:
  pushes:
    - body: base
      direction: [1.0, 0.0, 0.0]
      shape: rectangular
      peak_n: 61.1
      start_s: 1.0
      duration_s: 0.1
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.0
  azimuth_rad: 2.4
  elevation_rad: -0.3
