# Basin of attraction of RABBIT's HZD gait designed with margins (configs/gaits/rabbit_075_margin.yaml:
# `walkctl optimize-gait five_link -o rabbit_075_margin --speed 0.75 --range-margin 0.05 --friction-margin 0.2`,
# the joint ranges narrowed by 0.05 rad and a fifth of the friction cone kept in reserve), tracked by the hzd
# controller of ../five_link_hzd.yaml: the same grid as basin_five_link_hzd.yaml, whose gait rides its stance knee's
# range within 2 mrad (docs/hzd.md, "Basins of attraction"). The walk starts on the section t = T/2 at the gait's own state
# there, perturbed in the stance leg's angle and rate, runs its 30 steps (stop_on: []) and is judged walked and
# feasible (within the motors' limits, friction, joint ranges and clearance at every instant).
name: basin_five_link_hzd_margin
description: Basin over (q_pivot, qd_pivot) offsets at t = T/2 of the margin-designed RABBIT gait, 21 x 21, 30 steps.
base: ../five_link_hzd.yaml
overrides: ["simulation.steps=30", "simulation.start_phase=0.5", "simulation.initial_error.velocity=0.0",
            "simulation.stop_on=[]", "trajectory={kind: hzd, gait: rabbit_075_margin}"]
combine: product
axes:
  - {path: simulation.initial_error.offsets.q_pivot, grid: {start: -0.1, stop: 0.1, num: 21}}
  - {path: simulation.initial_error.offsets.qd_pivot, grid: {start: -0.5, stop: 0.5, num: 21}}
metrics: [steps_walked, walked, feasible, peak_torque]
