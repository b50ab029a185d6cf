# Passive compass gait (legs 5 kg, 1 m, a = b = 0.5 m, 10 kg hip mass) on a 0.03 rad slope, zero torque.
# `walkctl poincare` finds its period-one gait on the post-impact section from the nearby initial state
# below and reduces the map by the ground constraint (3 eigenvalues).
# The trajectory section only sets the time scale (max step time = 2 T); the passive walker ignores it.
name: compass_gait_passive
description: Passive compass gait on a slope; stable period-one gait, post-impact Poincare section.
robot: {use: compass_gait, slope: 0.03}
trajectory: {kind: pseudo_passive, step_length: 0.48, step_time: 0.9}
controller: passive
observer: none
saturation: none
simulation:
  steps: 40
  min_step_forward: 0.05
  initial_state:
    q: [-0.20, 3.6016]        # rad, swing foot on the ground: q2 = pi + 2 (slope - q1)
    qd: [0.90, -0.25]         # rad/s
  initial_error: {velocity: 0.0, position: 0.0}
poincare: {section: post_impact, guess: [-0.2, 0.9, -0.3], steps: 60}
expect:
  outcome: walks
  why: >-
    the passive gait is a stable period-one cycle on this slope (walkctl poincare on the post-impact
    section).
