# Chapter 4 comparison (Figs. 4.7-4.8): the same robot, gait (D = 0.4 m, T = 0.8 s), controller
# (Theorem 5.3.1 with the thesis's K~ and Theta = 20) and 5% initial velocity error, tracking the
# multi-step reference.  Compare with experiments/chapter4_pseudo_passive.yaml:
#   walkctl report results/chapter4_pseudo_passive.h5 results/chapter4_multi_step.h5
name: chapter4_multi_step
description: Chapter 4 comparison, multi_step reference, D = 0.4 m, T = 0.8 s, Theta = 20, no saturation.
robot: acrobot
trajectory: {kind: multi_step, step_length: 0.4, step_time: 0.8}
controller: {kind: analytical, gains: [-9.0, -6.0, -12.0, -8.0], theta: 20.0}
observer: none
saturation: none
simulation:
  steps: 5
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: infeasible
  violation: torque
  why: >-
    the multi-step reference repeats itself through the impact, so the thesis's K~ at Theta = 20 keeps
    the walk on it, unsaturated, but at 956 N m at t = 0 (the 39 N m actuator's limit x 24.5) and with the
    stance foot pulled off the ground (normal force -1.3 N). Clipped at 39 N m (saturation: actuator) it
    slips at 0.38 s (|T|/N 0.72 > 0.6) and reaches the singular set in the second step.
