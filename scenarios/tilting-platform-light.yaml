# Both feet on a board tilting about y through its top centre: ±5° (0.0873 rad) at 0.5 Hz.
name: tilting-platform-light
robot: ../robots/light.yaml
duration_s: 8.0
world:
  ground_height_m: -0.3
  platform:
    type: tilting
    axis: [0.0, 1.0, 0.0]
    amplitude: 0.0873
    frequency_hz: 0.5
    ramp_s: 1.0
controller:
  type: wbc
  description: ../controllers/default.yaml
