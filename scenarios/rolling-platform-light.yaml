# Both feet on a board driven along x: ±0.05 m at 0.5 Hz (after a 2 s smooth start): a peak
# acceleration of 0.49 m/s², whose quasi-static CoP demand z_G·a/g (0.034–0.047 m on the three
# robots) is at most half a sole's half-length (docs/scenario.md "The platforms").
name: rolling-platform-light
robot: ../robots/light.yaml
duration_s: 8.0
world:
  ground_height_m: -0.3
  platform:
    type: rolling
    axis: [1.0, 0.0, 0.0]
    amplitude: 0.05
    frequency_hz: 0.5
    ramp_s: 2.0
controller:
  type: wbc
  description: ../controllers/default.yaml
