# Hybrid zero dynamics on RABBIT (configs/robots/five_link.yaml): an impact-invariant gait designed by
# `walkctl optimize-gait five_link -o rabbit_075 --speed 0.75` (configs/gaits/rabbit_075.yaml: the integral of
# |u|^2 per distance at 0.75 m/s within 100 N m, 20 rad/s, a friction ratio of 0.54 = 0.6 x (1 - 0.1 margin),
# 0.10 m of clearance at mid-step, step time in [0.25, 0.75] s), tracked by the hzd controller (input-output
# linearization of the outputs with a PD of time scale epsilon = 0.1 s), within the motors' limits.
# The same robot as five_link_pseudo_passive.yaml, whose thesis method needs 13 kN m (docs/hzd.md compares).
name: five_link_hzd
description: RABBIT at 0.75 m/s on an optimized HZD gait, hzd controller (epsilon 0.1 s), within 100 N m.
robot: five_link
trajectory: {kind: hzd, gait: rabbit_075}
controller: {kind: hzd, epsilon: 0.1}
observer: none
saturation: actuator
simulation:
  steps: 100
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: post_impact, steps: 40}
expect:
  outcome: walks
  why: >-
    the gait's zero dynamics have a stable fixed point (delta^2 = 0.639) and the outputs' PD brings the 5 %
    velocity error onto it within a few steps, with at most 27 N m at the motors and the friction ratio
    within 0.6 (docs/hzd.md).
