# rabbit_075_margin: torque_squared per distance at 0.75 m/s, designed by walkctl optimize-gait on five_link
# Written by walkctl 0.2.0.dev0 (walkctl optimize-gait); every digit is kept so that the impact-invariance check on loading holds.
robot: five_link
fingerprint: e1756b4b5d013ba4
phase:
- 1.0
- 0.0
- 0.5
- 0.0
- 0.0
phase_source: virtual-leg angle linearized at q = [0.0, 3.141593, 0.0, 0.0, -0.236576]
outputs:
- - 0.0
  - 1.0
  - 0.0
  - 0.0
  - 0.0
- - 0.0
  - 0.0
  - 1.0
  - 0.0
  - 0.0
- - 0.0
  - 0.0
  - 0.0
  - 1.0
  - 0.0
- - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 1.0
alpha:
- - 3.7747387039597338
  - 3.601729227024738
  - 3.0044266354464026
  - 2.275344051956514
  - 2.2503297182817246
  - 2.5084466032198525
- - -0.36810137190658765
  - -0.31531968301119445
  - -0.03678633813421795
  - -0.10607190922997627
  - 0.11412494971928755
  - -0.06602151562459933
- - 0.06602151562459933
  - 0.3338039302831029
  - 1.335675235621314
  - 1.9772501942554923
  - 1.180302178126289
  - 0.36810137190658765
- - 0.5451037372451579
  - 0.4073620232328059
  - 0.16245094584579814
  - 0.17813331757268863
  - -0.03675587607535276
  - -0.08804231312478285
theta_plus: -0.2075296690385327
theta_minus: 0.2745764531904138
description: 'rabbit_075_margin: torque_squared per distance at 0.75 m/s, designed by walkctl optimize-gait on five_link'
design:
  walkctl: 0.2.0.dev0
  objective: torque_squared
  settings:
    speed: 0.75
    step_length: null
    step_time:
    - 0.25
    - 0.75
    degree: 5
    torque_limit: null
    rate_limit: null
    friction: 0.48
    clearance: 0.1
    samples: 31
    objective: torque_squared
    range_margin: 0.05
    normal_force_min: 0.05
    momentum_margin: 0.05
    delta2_max: 0.99
    seed: null
    perturbation: 0.1
    fixed_point: lifted
    tol: 1.0e-08
    max_iter: 500
  ipopt:
    status: Solve_Succeeded
    iterations: 28
    objective: 287.4500110765312
  optimizer:
    objective: 287.4500110765312
    step_time: 0.5051251066564973
    step_length: 0.37884382998081334
    delta2: 0.6289643185821213
    zeta_star: 327.3740422641095
    min_sigma2: 241.1190538899597
    friction_ratio: 0.4799992315240642
    peak_torque_fraction: 0.1973458200891473
    peak_rate_fraction: 0.6518330768075519
    min_normal_force_fraction: 0.5737980691493184
    clearance: 0.17835640292620886
    max_violation: 4.959839312391291e-11
    worst_constraint: 466.0
    alpha_difference: 3.552713678800501e-13
  verified:
    delta2: 0.6289643185821489
    zeta_star: 327.37404215360186
    exists: 1.0
    stable: 1.0
    step_time: 0.5051251067900379
    step_length: 0.3788438299808131
    speed: 0.7499999997788365
    peak_torque: 19.850281426396347
    peak_rate: 13.036661534198736
    friction_ratio: 0.47999923142665524
    min_normal_force: 180.12668989798416
    clearance: 0.17835640292438448
    min_height_inside: 0.012219480185819753
    range_margin: 0.049835088859979476
    objective_torque_squared: 287.456157627284
    objective_cost_of_transport: 0.20886839845731997
