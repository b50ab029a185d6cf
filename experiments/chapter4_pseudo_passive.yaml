# Chapter 4 comparison (Figs. 4.7-4.8): the same robot, gait (D = 0.4 m, T = 0.8 s), controller
# (Theorem 5.3.1 with the thesis's K~ and Theta = 20) and 5% initial velocity error, tracking the
# pseudo-passive reference.  Compare with experiments/chapter4_multi_step.yaml:
#   walkctl report results/chapter4_pseudo_passive.h5 results/chapter4_multi_step.h5
name: chapter4_pseudo_passive
description: Chapter 4 comparison, pseudo_passive reference, D = 0.4 m, T = 0.8 s, Theta = 20, no saturation.
robot: acrobot
trajectory: {kind: pseudo_passive, step_length: 0.4, step_time: 0.8}
controller: {kind: analytical, gains: [-9.0, -6.0, -12.0, -8.0], theta: 20.0}
observer: none
saturation: none
simulation:
  steps: 5
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: falls
  steps_walked: 3
  status: no_impact
  why: >-
    the pseudo-passive reference is not designed through the impact; with the thesis's K~ at Theta = 20
    (unsaturated) the peak hip torque grows step by step (1.2e3, 7.2e3, 1.9e4 N m) and in the fourth
    step the swing leg swings over (foot 1.96 m high after 2 T): no impact. With
    simulation.reference_end: continue it reached the singular set in the same step. The multi-step
    reference walks (chapter4_multi_step).
