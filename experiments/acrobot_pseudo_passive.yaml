# Default walk: the Acrobot tracks the pseudo-passive reference with the analytical
# controller of Theorem 5.3.1, from a 5% initial velocity error, under a 20 Nm torque limit.
name: acrobot_pseudo_passive
description: Acrobot, pseudo-passive reference (4.1.1), analytical tracking (5.3), +/-20 Nm.
robot: acrobot
trajectory: pseudo_passive
controller: analytical
observer: none
saturation: clip20
simulation:
  steps: 10
  method: DOP853
  rtol: 1.0e-9
  atol: 1.0e-10
  initial_error:
    velocity: 0.05
    position: 0.0
output:
  path: results/{name}.h5
  figures: true
expect:
  outcome: walks
  why: >-
    the analytical law of Theorem 5.3.1 rides out the 5 % initial error and the post-impact errors of
    the pseudo-passive reference under the 20 N m limit.
