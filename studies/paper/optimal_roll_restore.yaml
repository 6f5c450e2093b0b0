# Paper Sec. III.C, Figs. 14-15: maximise the side force over [0, T_v] and then restore the
# attitude (eq. 11, kappa = 10, T_v = 10 s, T_s = 5 s, T = 15 s) for the flexible wing
# sigma = 1.1 at 30 m/s with its torsional stiffness tripled against flutter (as
# fig7_roll_30ms.yaml, with its side-slip model: slide along the body span, weight fixed in
# A), trimmed for 488 N. The paper does not give N_tau for
# this case; 14 control points as in its other cases (knot spacing 1.15 s). Its initial
# guess (Fig. 14) is not tabulated: here a doublet within the limits, full right aileron to
# 5 s, full left from 6.4 s to 9 s, zero from 10 s (eq. 11 = -0.241 once fitted). Its
# optimum is the paper's Fig. 14 (-0.312 in 20 iterations, ~50 min alone; BENCHMARKS.md).
# The guess picks the basin: eq. (11) has a second minimum where the hinged wing rolls on to
# 90 deg, there its lift and so F_X vanish without restoring anything (held full right to
# 9 s, the optimiser found it: -0.182, rolled to 98 deg).
# dt = c / (M U) = 1/120 s: 1800 steps per simulation.
# Fidelity: prescribed wake of 25 chords (see optimal_roll.yaml).
study: optimal_roll_restore
description: Maximise the side force, then restore the attitude (paper eq. 11, Figs. 14-15)
kind: optimal_control
wing:
  preset: hale
  support: hinge
  elements: 32
  stiffness_factor: 1.1
  torsion_factor: 3.0
  aileron: { span_start: 0.5, span_end: 1.0, chord_fraction: 0.25 }
flight:
  speed_mps: 30.0
  altitude_m: 20000.0
  trim_lift_n: 488.0
  sideslip: true
  sideslip_axis: body
  gravity_frame: body
aero:
  chordwise_panels: 4
  wake_chords: 25.0
  wake: prescribed
simulation:
  duration_s: 15.0
  snapshot_every_steps: 100
optimal:
  cost: max_side_force_then_restore
  t_v_s: 10.0
  t_s_s: 5.0
  kappa: 10.0
  control_points: 14
  spline_order: 3
  max_aileron_deg: 10.5
  max_rate_deg_s: 15.0
  initial_guess:
    aileron_deg: [[0.0, 0.0], [0.7, 10.5], [5.0, 10.5], [6.4, -10.5], [9.0, -10.5], [10.0, 0.0], [15.0, 0.0]]
  tolerance: 0.001
  absolute_tolerance: 0.0001   # also stop at a cost change below 0.01 % (SLSQP's test)
  max_iterations: 20           # the optimal_roll.yaml cases stop in 19-21 iterations
  gradient: { method: forward, step: 0.001 }
