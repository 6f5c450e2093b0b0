# Quickstart: natural frequencies of the paper's HALE wing (Table 1), one semi-span clamped at
# its root, over the stiffness factor σ and the extra torsion factor. 12 tasks, seconds each.
#
#   flexwing run studies/quickstart.yaml        # writes results/
#   flexwing plan studies/quickstart.yaml --explain
study: quickstart
description: Natural frequencies of the cantilevered HALE semi-span over stiffness and torsion factors
kind: modal
wing:
  preset: hale
  support: cantilever
  elements: 16
modal:
  modes: 6
  about: undeformed
sweep:
  product:
    wing.stiffness_factor: [1.0, 1.1, 1.5, 2.0, 3.0, 10.0]
  zip:
    wing.torsion_factor: [1.0, 3.0]
