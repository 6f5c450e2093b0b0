# Paper Table 2 and Fig. 4: roll manoeuvre of the hinged HALE wing, trimmed for 488 N at
# 25 m/s and 20 km, over σ with and without side-slip; 7 s, free wake of 25 chords, 32
# elements, 4 chordwise panels (dt = c / (M U) = 0.01 s). Metrics peak_side_force_ratio
# (Table 2 max F_X/F_Z) and decay_rate_n_per_s (window from 4.5 s to the end).
#
# Aileron amplitude: the paper's Fig. 3 values are not in its text. Calibrated on σ = 10
# without side-slip (16 elements, 4 chordwise panels, prescribed wake of 10 chords) with this
# input shape: A = 10.5° (the paper's travel limit of Sec. III.C) settles at 15.8° of roll,
# peak F_X/L0 = 26 %; A = 22° settles at 33.2° with peak F_X/L0 = 45.9 %, the paper's 33° and
# 45.7 %. The file keeps the 10.5° limit; set 22.0 to compare with Table 2 directly.
study: table2_roll
description: Roll manoeuvre over σ with and without side-slip (paper Table 2, Fig. 4)
kind: manoeuvre
wing:
  preset: hale
  support: hinge
  elements: 32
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
control:
  aileron_deg: [[0.0, 0.0], [1.0, 10.5], [3.0, 10.5], [4.0, 0.0]]
sweep:
  product:
    wing.stiffness_factor: [1.0, 1.1, 1.5, 2.0, 3.0, 10.0]
    flight.sideslip: [false, true]
