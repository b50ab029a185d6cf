# rabbit_075: torque_squared per distance at 0.75 m/s, designed by walkctl optimize-gait on five_link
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
- - 3.7918716737563756
  - 3.5779728056538143
  - 2.9494432947217635
  - 2.2815535677680656
  - 2.203859800708841
  - 2.4913136334232107
- - -0.3657038954310038
  - -0.29572753023897935
  - -0.019859977571694637
  - -0.11043622723173256
  - 0.19700777877665662
  - -0.029365507610848322
- - 0.029365507610848322
  - 0.36126456503407217
  - 1.4258421448715561
  - 1.9421425365822211
  - 1.1899167296229105
  - 0.3657038954310038
- - 0.5286120964953414
  - 0.3865658674477348
  - 0.14434157536960737
  - 0.1625362061714239
  - -0.09743877782720124
  - -0.1216669236712413
theta_plus: -0.20709554376793532
theta_minus: 0.2750142824885695
description: 'rabbit_075: torque_squared per distance at 0.75 m/s, designed by walkctl optimize-gait on five_link'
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
    friction: 0.54
    clearance: 0.1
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
    iterations: 28
    objective: 267.1712770421314
  optimizer:
    objective: 267.1712770421314
    step_time: 0.5053034095326995
    step_length: 0.37897755714948933
    delta2: 0.6392095401875179
    zeta_star: 325.69738297188576
    min_sigma2: 242.08911583759945
    friction_ratio: 0.5399988975569098
    peak_torque_fraction: 0.2318018961411304
    peak_rate_fraction: 0.6500368415235422
    min_normal_force_fraction: 0.5424102953578447
    clearance: 0.1831011864404441
    max_violation: 1.2035904043719204e-13
    worst_constraint: 466.0
    alpha_difference: 1.7891244041834398e-13
  verified:
    delta2: 0.6392095401874728
    zeta_star: 325.69738297158517
    exists: 1.0
    stable: 1.0
    step_time: 0.5053034095330843
    step_length: 0.37897755714948933
    speed: 0.7499999999993591
    peak_torque: 23.180189614099167
    peak_rate: 13.000736830465414
    friction_ratio: 0.5399988975584572
    min_normal_force: 170.27343991449024
    clearance: 0.1831011864404326
    min_height_inside: 0.012234367675561408
    range_margin: 0.001983437956062449
    objective_torque_squared: 267.17913530331214
