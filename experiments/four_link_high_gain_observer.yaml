# The 4-link with its high-gain observer (section 6.1.3): through the embedding it measures the actuated
# angles and rates and qd1, and estimates q1. Without the observer this gait walks 150 steps
# (experiments/four_link_pseudo_passive.yaml); with it the walk fails in its third step even with 5 % initial
# error (in its second with the thesis's 20 %): after each impact the knees are off their constraints, so the
# embedded model the observer integrates is wrong, and its estimate of q1 drifts.
name: four_link_high_gain_observer
description: 4-link, pseudo-passive reference, analytical tracking through the embedding on high-gain estimates of q1.
robot: four_link
trajectory: four_link_pseudo_passive
controller: {kind: analytical, theta: 20}
observer: {kind: high_gain, theta: 20, initial_error: 0.05}
saturation: none
simulation:
  steps: 20
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: falls
  steps_walked: 2
  status: integration_failed
  why: >-
    after each impact the knees are off their constraints, so the embedded model the observer integrates
    is wrong; its estimate of q1 drifts and the loop blows up in the third step (the 4-link walks
    without the observer: four_link_pseudo_passive).
