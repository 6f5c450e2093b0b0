# Paper Sec. III.A by the eigenvalue method (issue 18): the σ = 1 HALE wing at 4° pitch,
# 20 km, with its weight, at paper resolution (16 elements on the semi-wing as the symmetric
# full span, 4 chordwise panels, 30 chords of wake), 81 speeds from 16 to 26 m/s by
# 0.125 m/s. Each speed: the static equilibrium, the coupled step linearised about it
# (frozen wake geometry) and its roots continued from the previous speed; the crossing is
# interpolated in the sweep's bracket. The identification of studies/paper/flutter.yaml
# finds 21.92 m/s there. Tables and metrics as studies/paper/flutter.yaml.
study: flutter_paper_eigenvalues
description: Flutter of the σ = 1 HALE wing at 4° pitch by the eigenvalues of the linearised step, 81 speeds
kind: flutter
wing:
  preset: hale
  support: cantilever
  stiffness_factor: 1.0
  elements: 16
flight:
  altitude_m: 20000.0
  pitch_deg: 4.0
  gravity: true
aero:
  chordwise_panels: 4
  wake_chords: 30.0
flutter:
  speed_min_mps: 16.0
  speed_max_mps: 26.0
  speed_step_mps: 0.125
  refine_tolerance_mps: 0.0
  method: eigenvalues
