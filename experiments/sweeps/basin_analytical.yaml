# Basin of attraction of the analytical controller on the multi-step gait: the walk starts on the
# Poincare section t = T/2 at the fixed point (the reference state there) perturbed in q1 and qd1.
name: basin_analytical
description: Basin of attraction over (q_pivot, qd_pivot) offsets at the section t = T/2, 41 x 41 grid, 20 steps.
base: ../acrobot_multi_step.yaml
overrides: ["simulation.steps=20", "simulation.start_phase=0.5", "simulation.initial_error.velocity=0.0"]
combine: product
axes:
  - {path: simulation.initial_error.offsets.q_pivot, grid: {start: -0.2, stop: 0.2, num: 41}}
  - {path: simulation.initial_error.offsets.qd_pivot, grid: {start: -1.5, stop: 1.5, num: 41}}
metrics: [steps_walked, walked, peak_torque]
