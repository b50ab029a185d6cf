# three_link_torso_05: torque_squared per distance at 0.5 m/s, designed by walkctl optimize-gait on three_link_torso
# Written by walkctl 0.2.0.dev0 (walkctl optimize-gait); every digit is kept so that the impact-invariance check on loading holds.
robot: three_link_torso
fingerprint: b2e642e25c0a2d6b
phase:
- 1.0
- 0.0
- 0.0
phase_source: virtual-leg angle linearized at q = [0.0, 3.141593, -0.125328]
outputs:
- - 0.0
  - 1.0
  - 0.0
- - 0.0
  - 0.0
  - 1.0
alpha:
- - 3.4190937748308214
  - 3.413217447170513
  - 3.4011033929578343
  - 3.0734539982611873
  - 2.9119111692800477
  - 2.864091532348765
- - 0.18806365136298053
  - 0.09775387585301819
  - 0.0207078038965896
  - 0.025676815834443673
  - 0.00450351652791498
  - -0.0894374698780476
theta_plus: -0.13875056062051438
theta_minus: 0.13875056062051408
description: 'three_link_torso_05: torque_squared per distance at 0.5 m/s, designed by walkctl optimize-gait on
  three_link_torso'
design:
  walkctl: 0.2.0.dev0
  objective: torque_squared
  settings:
    speed: 0.5
    step_length: null
    step_time:
    - 0.25
    - 0.75
    degree: 5
    torque_limit: null
    rate_limit: null
    friction: 0.54
    clearance: null
    samples: 31
    objective: torque_squared
    range_margin: 0.002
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
    iterations: 17
    objective: 23.62618830983691
  optimizer:
    objective: 23.62618830983691
    step_time: 0.5532231650128668
    step_length: 0.276611582371993
    delta2: 0.9168901262376
    zeta_star: 247.20251293768766
    min_sigma2: 241.1987722891904
    friction_ratio: 0.17335883362552515
    peak_torque_fraction: 0.0529798716330203
    peak_rate_fraction: 0.07381275952597852
    min_normal_force_fraction: 0.8588719941914648
    max_violation: 1.3444040325438777e-10
    worst_constraint: 320.0
    alpha_difference: 8.43769498715119e-15
  verified:
    delta2: 0.9168901262376168
    zeta_star: 247.20251243336733
    exists: 1.0
    stable: 1.0
    step_time: 0.5532231658678846
    step_length: 0.276611582371993
    speed: 0.4999999989842268
    peak_torque: 7.258242386489712
    peak_rate: 1.3212483942792912
    friction_ratio: 0.1733588335672862
    min_normal_force: 294.8936992813888
    clearance: 0.0022008457229950595
    min_height_inside: -0.0005999306067502319
    range_margin: 1.3119363486370195
    objective_torque_squared: 23.628953886318275
