# Hybrid zero dynamics on the 4-link with knees (configs/robots/four_link.yaml): a gait designed by
# `walkctl optimize-gait four_link -o four_link_05 --speed 0.5` (configs/gaits/four_link_05.yaml, within the
# table's 39 N m and 17.9 rad/s, friction ratio 0.54, 0.10 m clearance), tracked by the hzd controller.
# Compare four_link_pseudo_passive.yaml: the thesis's method on the same robot needs 1.4 kN m after each impact.
name: four_link_hzd
description: 4-link at 0.5 m/s on an optimized HZD gait, hzd controller (epsilon 0.1 s), within 39 N m.
robot: four_link
trajectory: {kind: hzd, gait: four_link_05}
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
    the zero dynamics' fixed point is stable (delta^2 = 0.634, the full map's dominant eigenvalue 0.63422)
    and the walk needs at most 6.2 N m (docs/hzd.md).
