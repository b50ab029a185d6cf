# four_link_05: torque_squared per distance at 0.5 m/s, designed by walkctl optimize-gait on four_link
# Written by walkctl 0.2.0.dev0 (walkctl optimize-gait); every digit is kept so that the impact-invariance check on loading holds.
robot: four_link
fingerprint: 0a38151cb14f72cf
phase:
- 1.0
- 0.0
- 0.5
- 0.0
phase_source: virtual-leg angle linearized at q = [0.0, 3.141593, 0.0, 0.0]
outputs:
- - 0.0
  - 1.0
  - 0.0
  - 0.0
- - 0.0
  - 0.0
  - 1.0
  - 0.0
- - 0.0
  - 0.0
  - 0.0
  - 1.0
alpha:
- - 3.336447717705867
  - 3.043240625698421
  - 2.477174703354736
  - 2.7248207543761653
  - 2.748452391300637
  - 2.9467375894737193
- - -0.19437012606970436
  - -0.17100537756749434
  - 0.22730164478248457
  - -0.10646292182376774
  - -0.020169157286737103
  - -0.19725691831427533
- - 0.19725691831427533
  - 0.7505137331252902
  - 1.2951401598683627
  - 0.8680070513241227
  - 0.6042059547634144
  - 0.19437012606970436
theta_plus: -0.09886913383055528
theta_minus: 0.09742932640780426
description: 'four_link_05: torque_squared per distance at 0.5 m/s, designed by walkctl optimize-gait on four_link'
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
    iterations: 30
    objective: 19.285183989576836
  optimizer:
    objective: 19.285183989576836
    step_time: 0.39008974644821015
    step_length: 0.19504487322292677
    delta2: 0.6342176499346279
    zeta_star: 6.852240255264586
    min_sigma2: 5.744898246645958
    friction_ratio: 0.5030808727646144
    peak_torque_fraction: 0.12841938883560763
    peak_rate_fraction: 0.5420132584525443
    min_normal_force_fraction: 0.5730914791891069
    clearance: 0.10000006175302795
    max_violation: 1.1783074516102943e-12
    worst_constraint: 442.0
    alpha_difference: 5.124789481669723e-13
  verified:
    delta2: 0.634217649934602
    zeta_star: 6.852240255259816
    exists: 1.0
    stable: 1.0
    step_time: 0.39008974644831995
    step_length: 0.19504487322292663
    speed: 0.4999999999968383
    peak_torque: 5.0083561645922945
    peak_rate: 9.702037326299914
    friction_ratio: 0.503080872740271
    min_normal_force: 56.22027410853833
    clearance: 0.10000006175301179
    min_height_inside: 0.007799436745401622
    range_margin: 0.05326547970557665
    objective_torque_squared: 19.28692047479094
