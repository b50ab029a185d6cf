# The 4-link (section 2.1.2) tracks its pseudo-passive reference (4.1.2): the knees follow the constraints
# (4.3) by feedback linearization, the hip law is the analytical design (5.3) on the embedded Acrobot (3.2).
# The pseudo-passive step is not designed through the impact, and every impact breaks its zero-slope knee
# constraints (the knee velocities jump), so, as for the Acrobot's pseudo-passive gait, the closed loop
# does not converge to the reference but to its own periodic walk (post-impact error about 2.06, steps of
# 0.496 s instead of 0.5 s). With Theta = 20 it walks 150 steps; with Theta = 10 (the designed default) or 5
# it flies off in its second step. The torques right after each impact are large (hundreds of N m) because
# the knee loop and the hip law correct the knee-velocity jump at once. `walkctl poincare` finds that walk's
# fixed point on the 8-D section t = T/2. The multi-step 4-link gait (4.2.2) has no feasible design with our
# parameters (docs/four-link.md).
name: four_link_pseudo_passive
description: 4-link, pseudo-passive reference (4.1.2), analytical tracking (Theta 20) through the embedding, no saturation.
robot: four_link
trajectory: four_link_pseudo_passive
controller: {kind: analytical, theta: 20}
observer: none
saturation: none
simulation:
  steps: 20
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 150}
expect:
  outcome: infeasible
  violation: torque
  why: >-
    the analytical law at Theta = 20 converges to its own periodic walk (the impacts break the knee
    constraints), with 582 N m at t = 0 and about 1.4 kN m at the hip after each impact against the
    39 N m actuators. Clipped at 39 N m it falls in the second step (docs/four-link.md).
