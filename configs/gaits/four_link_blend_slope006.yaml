# The 4-link (configs/robots/four_link.yaml) down a 0.06 rad slope on a gait that is NOT designed: the outputs
# are the actuated joints, alpha_2..alpha_5 lie on the straight line between the symmetric step's end postures
# (D = 0.3 m) with the swing knee bent 0.5 rad at mid-step, and alpha_0, alpha_1 follow by impact invariance
# (walkctl.trajectories.hzd_gait.blend_constraints). Its zero dynamics have a stable fixed point
# (delta^2 = 0.968, zeta* = 100.3 (kg m^2/s)^2), a step of 0.108 s: a periodic motion of the ideal law, not a
# walk a robot could do (docs/hzd.md). Written by walkctl; the numbers carry every digit so that the
# impact-invariance check on loading holds to 1e-9.
robot: four_link (slope 0.06)
fingerprint: a62913c269297b6f
phase:
- 1.0
- 0.0
- 0.5
- 0.0
phase_source: virtual-leg angle linearized at q = [0.06, 3.141593, 0.0, 0.0]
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
- - 3.442729199143165
  - 3.918017191663488
  - 3.2018199627004673
  - 3.081365344479119
  - 2.96091072625777
  - 2.8404561080364212
- - -6.123233995736766e-17
  - -1.1495013161312166
  - 0.0
  - 0.0
  - 0.0
  - 0.0
- - 0.0
  - 0.21109622538611975
  - 0.47552825814757677
  - 0.4755282581475768
  - 0.2938926261462366
  - 6.123233995736766e-17
theta_plus: -0.09056827277668592
theta_minus: 0.210568272776686
description: 4-link blend gait down 0.06 rad (not designed)
design:
  construction: walkctl.trajectories.hzd_gait.blend_constraints(robot, step_length=0.3, degree=5, knee_bend=0.5)
