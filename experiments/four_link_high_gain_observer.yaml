# The 4-link with its high-gain observer (section 6.1.3): through the embedding it measures the actuated
# angles and rates and qd1, and estimates q1. The 4-link pseudo-passive walk itself falls in its third step
# (experiments/four_link_pseudo_passive.yaml), so this cannot walk 20 steps; with the thesis's 20 % initial
# error the estimate's peaking throws it off in the first step, so 5 % is used.
name: four_link_high_gain_observer
description: 4-link, pseudo-passive reference, analytical tracking through the embedding on high-gain estimates of q1.
robot: four_link
trajectory: {kind: four_link_pseudo_passive, step_length: 0.2, step_time: 0.5, knee_bend: 0.2, stance_bend: -0.1, swing_bend: 0.3}
controller: analytical
observer: {kind: high_gain, theta: 20, initial_error: 0.05}
saturation: none
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
