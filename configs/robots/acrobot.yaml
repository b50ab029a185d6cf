# The Acrobot walker of section 2.1.1: two identical straight legs joined at the hip (2.8), (2.19).
# Project defaults (the thesis gives no numbers): uniform legs of 5 kg and 1 m, centre of mass
# at 0.5 m, inertia m l^2/12. The hip point mass is 0 here; compass_gait sets it.
kind: planar_biped
description: Acrobot of section 2.1.1, two identical uniform legs
source: project default (the thesis gives no numeric parameters)
segments:
  - {name: stance_leg, parent: null, joint: pivot, length: 1.0, mass: 5.0, com: 0.5, inertia: null}
  - {name: swing_leg, parent: stance_leg, joint: hip, mirror: stance_leg}
point_masses: [{at: hip, mass: 0.0}]
hip: hip
swing_foot: swing_leg
gravity: 9.81
slope: 0.0
