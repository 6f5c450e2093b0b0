# Paper Sec. III.C with the paper's aerodynamics: the optimal roll (eq. 10) of the sigma = 3
# wing with T_v = 75 % of T = 7 s, optimised with the FREE wake. A free-wake simulation costs
# about 5x a prescribed one, so this run continues from the prescribed-wake optimum instead of
# the zero guess: `initial_guess.coefficients_deg` is the `x` of the last `iterates` row of
# that task of optimal_roll.yaml (eq. 10 = 0.032 % there; rounded to 1e-6 deg). Iteration 0
# is then the prescribed optimum flown with the free wake: the fidelity gap of the cheaper
# optimisation. Otherwise the settings of optimal_roll.yaml; capped at 8 iterations.
study: optimal_roll_free_wake
description: Optimal roll to a target side force with the free wake, from the prescribed-wake optimum
kind: optimal_control
wing:
  preset: hale
  support: hinge
  elements: 32
  stiffness_factor: 3.0
  aileron: { span_start: 0.5, span_end: 1.0, chord_fraction: 0.25 }
flight:
  speed_mps: 25.0
  altitude_m: 20000.0
  trim_lift_n: 488.0
aero:
  chordwise_panels: 4
  wake_chords: 25.0
  wake: free
simulation:
  duration_s: 7.0
  snapshot_every_steps: 50
optimal:
  cost: target_side_force
  target_side_force_ratio: 0.41
  t_v_fraction: 0.75
  control_points: 14
  spline_order: 3
  max_aileron_deg: 10.5
  max_rate_deg_s: 15.0
  initial_guess:
    coefficients_deg: [0.0, 2.689622, 7.742277, 8.843698, 8.711962, 8.612491, 7.880444, 7.478043,
                       6.551369, 3.477862, 1.427385, 0.565650, -0.224307, 1.048027, 0.298724, -0.459755]
  tolerance: 0.001
  absolute_tolerance: 0.0001
  max_iterations: 8
  gradient: { method: forward, step: 0.001 }
