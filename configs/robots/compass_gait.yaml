# Compass gait: the default Acrobot legs plus a 10 kg point mass at the hip (a = b = 0.5 m).
kind: planar_biped
description: compass gait, the Acrobot with a hip mass
source: project default (the thesis gives no numeric parameters); the hip mass as in Drake's CompassGait
segments:
  - {name: stance_leg, parent: null, joint: pivot, length: 1.0, mass: 5.0, com: 0.5, inertia: null}
  - {name: swing_leg, parent: stance_leg, joint: hip, mirror: stance_leg}
point_masses: [{at: hip, mass: 10.0}]
hip: hip
swing_foot: swing_leg
gravity: 9.81
slope: 0.0
