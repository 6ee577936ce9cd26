# Both feet on a board driven along x: ±0.1 m at 0.5 Hz (after a 1 s smooth start).
name: rolling-platform-light
robot: ../robots/light.yaml
duration_s: 8.0
world:
  ground_height_m: -0.3
  platform:
    type: rolling
    axis: [1.0, 0.0, 0.0]
    amplitude: 0.1
    frequency_hz: 0.5
    ramp_s: 1.0
controller:
  type: wbc
  description: ../controllers/default.yaml
