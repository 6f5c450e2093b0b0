# Paper Fig. 2: the hinged HALE wing trimmed for 488 N at 25 m/s and 20 km over the stiffness
# factor σ; tip displacements (metrics tip_d{x,y,z}_a_over_l: body frame A, the paper's
# components; tip_d{x,y,z}_over_l: in G), sweep_deg and the trim pitch (pitch_deg, Fig. 2b).
# Paper resolution: 32 elements, 4 chordwise panels, frozen wake of 25 chords.
study: fig2_trim
description: Trimmed static deflection and pitch of the hinged HALE wing over σ (paper Fig. 2)
kind: trim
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
sweep:
  product:
    wing.stiffness_factor: [1.0, 1.1, 1.5, 2.0, 3.0, 10.0]
