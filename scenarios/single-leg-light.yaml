# Shift onto the left foot, unload and lift the right one, swing it along a sinusoid, and take
# 290 N / 30 ms shocks at the base from 4 directions (the paper's single-foot shocks).
name: single-leg-light
robot: ../robots/light.yaml
duration_s: 12.0
single_leg:
  support: left_foot
  shift_start_s: 0.5
  shift_duration_s: 1.5
  unload_duration_s: 0.3
  lift_height_m: 0.05
  lift_duration_s: 0.5
  swing_amplitude_m: 0.08
  swing_frequency_hz: 0.5
world:
  pushes:
    - {body: base, direction: [1.0, 0.0, 0.0], shape: rectangular, peak_n: 118.2, start_s: 4.0, duration_s: 0.03}
    - {body: base, direction: [0.0, 1.0, 0.0], shape: rectangular, peak_n: 118.2, start_s: 6.0, duration_s: 0.03}
    - {body: base, direction: [-1.0, 0.0, 0.0], shape: rectangular, peak_n: 118.2, start_s: 8.0, duration_s: 0.03}
    - {body: base, direction: [0.0, -1.0, 0.0], shape: rectangular, peak_n: 118.2, start_s: 10.0, duration_s: 0.03}
controller:
  type: wbc
  description: ../controllers/default.yaml
video:
  distance_m: 3.0
  azimuth_rad: 2.4
  elevation_rad: -0.3
