name: acrobot_multi_step
description: Acrobot, multi-step reference (4.2.1), analytical tracking (5.3), no
  saturation.
robot:
  kind: acrobot
  leg_mass: 5.0
  leg_length: 1.0
  leg_com: 0.5
  leg_inertia: null
  hip_mass: 0.0
  gravity: 9.81
  slope: 0.0
trajectory:
  step_length: 0.25
  step_time: 0.7
  xi2_bracket: null
  root_tolerance: 1.0e-13
  rtol: 1.0e-12
  atol: 1.0e-12
  horizon: 1.6
  samples: 2001
  kind: multi_step
controller:
  kind: analytical
  gains: null
  theta: 10.0
  normalized_poles:
  - -1.0
  - -2.0
  - -3.0
  k1_margin: 1.5
observer:
  kind: none
saturation:
  kind: none
simulation:
  steps: 20
  method: DOP853
  rtol: 1.0e-09
  atol: 1.0e-10
  initial_error:
    velocity: 0.05
    position: 0.0
    dq1: 0.0
    dq2: 0.0
    dqd1: 0.0
    dqd2: 0.0
  initial_state: null
  start_phase: 0.0
  pushes: []
  max_step_time: 2.0
  min_hip_height: 0.5
  min_step_forward: 0.02
  sample_time: 0.002
plant: {}
poincare:
  section: time
  phase: 0.5
  guess: null
  tolerance: 1.0e-09
  max_iterations: 12
  step: 1.0e-05
  check_step: 1.0e-06
  rtol: 1.0e-12
  atol: 1.0e-12
  steps: 150
  workers: 2
output:
  path: results/{name}.h5
  figures: true
