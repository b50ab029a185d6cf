# The 4-link with its high-gain observer (section 6.1.3): through the embedding it measures the actuated
# angles and every rate, and estimates q1. The thesis's observer integrates the generalized Acrobot's model,
# exact only while the knees are on their constraints; each impact leaves the knee rates 0.6 and 0.2 rad/s
# off them, the estimate of q1 drifts (0.12 rad in step 2) and the walk fails in its third step
# (--set observer.dynamics=embedded). With the robot's own accelerations in eta2', eta4' (dynamics: robot,
# the default; docs/observers.md) the q1 error falls from 0.047 rad in the first step to 3e-6 and the walk
# goes on; it walks for Theta = 10..80 with 5 % initial error. With the thesis's 20 % only Theta = 10 walks:
# the first step's peaking through the unsaturated law, before any impact.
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
  outcome: infeasible
  violation: torque
  why: >-
    the observer's model includes the robot's own dynamics off the knee constraints, so the q1 estimate
    converges through every impact (max error 0.047 rad in step 1, 3e-6 rad from step 3 on); the walk
    it estimates asks 107 N m at t = 0 (1.5 kN m at its peak) of a 39 N m actuator (docs/four-link.md).
