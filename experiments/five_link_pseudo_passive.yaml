# The 5-link RABBIT biped (a torso, two femurs, two tibias; configs/robots/five_link.yaml, added without
# any code of its own) on a pseudo-passive gait: the knees and the torso follow constraints phi_k(q2),
# so RABBIT is a generalized Acrobot (section 3.2), tracked by the analytical law (Theorem 5.3.1) at
# Theta = 20 through the constrained-joint loop, as the 4-link. The thesis has no 5-link; every number
# of the gait is a project choice (configs/trajectories/five_link_pseudo_passive.yaml).
name: five_link_pseudo_passive
description: 5-link RABBIT, pseudo-passive reference with knee and torso constraints, analytical tracking (Theta 20).
robot: five_link
trajectory: five_link_pseudo_passive
controller: {kind: analytical, theta: 20}
observer: none
saturation: none
simulation:
  steps: 20
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 40}
