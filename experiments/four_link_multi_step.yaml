# The 4-link on the nearest faithful variant of its multi-step gait (4.2.2; configs/trajectories/
# four_link_multi_step.yaml): zero-slope knee constraints (4.3) and the multi-step design (4.2.1) on the
# embedded Acrobot. It tunes (xi2(0) = 2.22126, w_ref = -8.80 + 12.20 t, reference torque up to 14.7 N m,
# landing error 7e-13 m) and walks 150 steps with the analytical law at Theta = 20, with a stable fixed point
# (spectral radius 0.754). It does not converge to its reference: each real impact leaves the knee rates off
# their zero-slope constraints, so the post-impact Acrobot coordinates are not the designed ones, and the
# walk settles on its own periodic orbit, post-impact xi error 2.59 (the pseudo-passive walk's: 2.06) and
# steps of 0.514 s instead of 0.5 s (docs/four-link.md).
name: four_link_multi_step
description: 4-link, multi-step reference on the embedded Acrobot with zero-slope knee constraints, analytical tracking (Theta 20).
robot: four_link
trajectory: four_link_multi_step
controller: {kind: analytical, theta: 20}
observer: none
saturation: none
simulation:
  steps: 20
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 150, max_iterations: 40}
expect:
  outcome: infeasible
  violation: torque
  why: >-
    the analytical law at Theta = 20 tracks the embedded Acrobot's multi-step reference; the knee loop
    absorbs the knee-velocity jump of every impact, and the walk settles on a stable periodic orbit of its
    own (spectral radius 0.754), at 3.3 kN m after every impact against the 39 N m actuators, with the
    stance foot pulled off the ground. Clipped at 39 N m it falls in the second step (docs/four-link.md).
