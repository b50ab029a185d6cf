# Basin of attraction of HZD gait four_link_05, hzd controller
# (../four_link_hzd.yaml), beside the other method on the same robot
# (docs/hzd.md, "Basins of attraction"): the walk starts on the section t = T/2 at the
# gait's own state there, perturbed in the stance leg's angle and rate. Every walk runs its 30 steps (stop_on: [],
# so that a walk beyond the robot's limits still shows whether the law brings it back) and is judged twice: walked
# (30 steps, whatever the torque) and feasible (within the motors' limits, friction, joint ranges and clearance at
# every instant, walkctl.analysis.feasibility): the basin a robot could use is the feasible one.
name: basin_four_link_hzd
description: Basin over (q_pivot, qd_pivot) offsets at the section t = T/2, 21 x 21 grid, 30 steps, walked and feasible.
base: ../four_link_hzd.yaml
overrides: ["simulation.steps=30", "simulation.start_phase=0.5", "simulation.initial_error.velocity=0.0",
            "simulation.stop_on=[]"]
combine: product
axes:
  - {path: simulation.initial_error.offsets.q_pivot, grid: {start: -0.1, stop: 0.1, num: 21}}
  - {path: simulation.initial_error.offsets.qd_pivot, grid: {start: -0.5, stop: 0.5, num: 21}}
metrics: [steps_walked, walked, feasible, peak_torque]
