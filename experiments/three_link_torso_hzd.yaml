# Hybrid zero dynamics on the 3-link biped with a torso (configs/robots/three_link_torso.yaml): a gait designed
# by `walkctl optimize-gait three_link_torso -o three_link_torso_05 --speed 0.5 --clearance -1` (no knees: the
# swing foot cannot clear the ground at mid-step, so no clearance is asked, and the verdict does not judge
# scuffing), tracked by the hzd controller within the table's limits.
name: three_link_torso_hzd
description: 3-link with a torso at 0.5 m/s on an optimized HZD gait, hzd controller (epsilon 0.1 s).
robot: three_link_torso
trajectory: {kind: hzd, gait: three_link_torso_05}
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
    the zero dynamics' fixed point is stable (delta^2 = 0.917) and the walk needs at most 7.3 N m; the
    knee-less swing leg passes through the ground at mid-step, as the compass gait's does (docs/hzd.md).
