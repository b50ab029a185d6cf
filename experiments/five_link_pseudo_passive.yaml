# The 5-link RABBIT biped (a torso, two femurs, two tibias; configs/robots/five_link.yaml, added without
# any code of its own) on a pseudo-passive gait: the knees and the torso follow constraints phi_k(q2),
# so RABBIT is a generalized Acrobot (section 3.2), tracked by the analytical law (Theorem 5.3.1) at
# Theta = 25 through the constrained-joint loop. It walks 20 steps and has a stable Poincare fixed point
# (10-D time section, spectral radius 0.194), but every step starts with a hip torque of about 13 kN m:
# the zero-slope constraints (4.3) are broken by the impact, the knees and torso carry angular momentum
# the embedded Acrobot does not see, and the Theta^3 gain turns that xi2 error into the torque peak.
# The constraints that would keep them on (the cyclic slopes (4.27)-(4.28)) put the singular set of the
# linearization inside every step. Numbers and what would unblock it: docs/four-link.md, "The 5-link".
# Every number of the gait is a project choice (configs/trajectories/five_link_pseudo_passive.yaml).
name: five_link_pseudo_passive
description: 5-link RABBIT, pseudo-passive reference with knee and torso constraints, analytical tracking (Theta 25).
robot: five_link
trajectory: five_link_pseudo_passive
controller: {kind: analytical, theta: 25, k1_margin: 3.0}
observer: none
saturation: none
simulation:
  steps: 20
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 40, max_iterations: 40}
expect:
  outcome: infeasible
  violation: torque
  why: >-
    the analytical law at Theta = 25 walks 20 steps and has a stable fixed point (spectral radius 0.194),
    but its swing hip motor needs 5.5 kN m at t = 0 and both hip motors a steady 13.1 kN m at each step
    start against RABBIT's 100 N m, the stance foot is pulled off the ground (normal force -1.8 kN) and the
    swing hip motor turns at 20.9 rad/s in step 2 (limit 20): the constrained joints leave their
    constraints at every impact (docs/four-link.md). Clipped at 100 N m per motor it fails in the first step.
