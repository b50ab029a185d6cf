# The 4-link of section 2.1.2: two legs of a shank and a thigh, knees actuated.
# Project defaults: thigh and shank uniform rods of 2.5 kg and 0.5 m, so that a leg with its knee
# locked straight is the default Acrobot leg. Joint order of (2.26): q1 pivot, q2 hip, q3 stance
# knee, q4 swing knee. Knee ranges forbid hyperextension (stance knee bends to negative angles,
# swing knee to positive ones, with this table's sign convention).
kind: planar_biped
description: 4-link biped of section 2.1.2, uniform thighs and shanks
source: project default (the thesis gives no numeric parameters)
segments:
  - {name: stance_shank, parent: null, joint: pivot, length: 0.5, mass: 2.5, com: 0.25, inertia: null}
  - {name: stance_thigh, parent: stance_shank, joint: stance_knee, length: 0.5, mass: 2.5, com: 0.25,
     inertia: null, range: [-2.5, 0.05]}
  - {name: swing_thigh, parent: stance_thigh, joint: hip, mirror: stance_thigh}
  - {name: swing_shank, parent: swing_thigh, joint: swing_knee, mirror: stance_shank, range: [-0.05, 2.5]}
point_masses: [{at: hip, mass: 0.0}]
hip: hip
swing_foot: swing_shank
gravity: 9.81
slope: 0.0
