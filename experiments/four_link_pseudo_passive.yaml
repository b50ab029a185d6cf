# The 4-link (section 2.1.2) tracks its pseudo-passive reference (4.1.2): the knees follow the constraints
# (4.3) by feedback linearization, the hip law is the analytical design (5.3) on the embedded Acrobot (3.2).
# The pseudo-passive step is not designed through the impact, and its zero-slope knee constraints are broken
# by every impact (the knee velocities jump), so, as for the Acrobot in Chapter 4, the walk degrades step by
# step: with our parameters it falls in its third step (exit code 3). The multi-step 4-link gait (4.2.2),
# which would fix this, has no feasible design with our parameters (see the 4-link closing note).
name: four_link_pseudo_passive
description: 4-link, pseudo-passive reference (4.1.2), analytical tracking through the embedding, no saturation.
robot: four_link
trajectory: {kind: four_link_pseudo_passive, step_length: 0.2, step_time: 0.5, knee_bend: 0.2, stance_bend: -0.1, swing_bend: 0.3}
controller: analytical
observer: none
saturation: none
simulation:
  steps: 10
  initial_error: {velocity: 0.05, position: 0.0}
