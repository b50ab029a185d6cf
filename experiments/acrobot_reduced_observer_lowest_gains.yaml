# The lowest equal observer gains that still walk 20 steps with 50 % initial estimate error: a scan over
# k2 = k4 in {10, 12, 15, 18, 21, ...} fell at 10, 12 and 15 and walked from 18 on (unequal pairs: (30, 10)
# walks, (18, 10), (20, 5), (10, 30) fall). The thesis reports k2 = 1, k4 = 2 with 2 % error for its robot.
name: acrobot_reduced_observer_lowest_gains
description: As acrobot_reduced_observer with k2 = k4 = 18, the lowest equal gains that walk 20 steps (scan 10, 12, 15, 18, ...).
robot: acrobot
trajectory: multi_step
controller: {kind: analytical, theta: 5}
observer: {kind: reduced, k2: 18, k4: 18, initial_error: 0.5}
saturation: {kind: clip, tau_max: 20}
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: walks
  why: >-
    k2 = k4 = 18 are the lowest equal gains that walk 20 steps with 50 % initial estimate error (15
    falls).
