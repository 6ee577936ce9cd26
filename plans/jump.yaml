# A forward jump of 0.3 m with both feet: 1.5 s of double support, 0.25 s of flight, landing and
# coming to rest. Mocca humanoid. (The flight was 0.3 s before the planner bounded the vertical CoM
# acceleration to 0.5 g and the hip-to-sole distance to [0.6, 0.95] of the leg: with both bounds
# the take-off speed a 0.3 s flight needs is not built up within the leg's stroke; the planner
# reports that plan infeasible.)
robot: ../robots/humanoid.yaml
duration_s: 4.0
effectors:
  - name: left_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.5, position_m: [0, 0.1, 0]}
      - {start_s: 1.75, end_s: 4, position_m: [0.3, 0.1, 0]}
  - name: right_foot
    type: surface
    half_extents_m: [0.11, 0.06]
    friction: 0.7
    contacts:
      - {start_s: 0, end_s: 1.5, position_m: [0, -0.1, 0]}
      - {start_s: 1.75, end_s: 4, position_m: [0.3, -0.1, 0]}
planner:
  knot_dt_s: 0.05
  weights: {force_rate: 1.0e-3}
