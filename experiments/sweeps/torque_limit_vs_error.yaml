# Which torque limits still walk, against the initial velocity error (multi-step gait, analytical).
name: torque_limit_vs_error
description: Torque limit against initial velocity error, 12 x 9 grid, 20 steps.
base: ../acrobot_multi_step.yaml
overrides: ["simulation.steps=20", "saturation={kind: clip, tau_max: 20.0}"]
combine: product
axes:
  - {path: saturation.tau_max, grid: {start: 2.0, stop: 24.0, num: 12}}
  - {path: simulation.initial_error.velocity, grid: {start: -0.2, stop: 0.2, num: 9}}
metrics: [steps_walked, walked, peak_torque, rms_tracking_error]
