# Hybrid zero dynamics on the 4-link (configs/robots/four_link.yaml) down a 0.06 rad slope: the hzd controller
# (input-output linearization of the virtual constraints, epsilon = 0.05 s) tracks an impact-invariant gait that
# is not designed (configs/gaits/four_link_blend_slope006.yaml: a blend between the step's end postures). Its
# zero dynamics have a stable fixed point, and the walk starts on it with a 5 % velocity error; but the gait
# pulls the stance foot down and the swing foot scuffs, so it is not a walk a robot could do (docs/hzd.md).
name: four_link_hzd_blend_slope
description: 4-link down 0.06 rad, an undesigned impact-invariant gait tracked by the hzd controller.
robot: {use: four_link, slope: 0.06}
trajectory: {kind: hzd, gait: four_link_blend_slope006}
controller: {kind: hzd, epsilon: 0.05}
observer: none
saturation: none
simulation:
  steps: 20
  max_step_time: 1.5
  initial_error: {velocity: 0.05, position: 0.0}
