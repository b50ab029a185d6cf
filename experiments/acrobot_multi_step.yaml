# The Acrobot tracks the cyclic multi-step reference (4.2.1) with the analytical controller.
# Because the reference is designed through the impact map, the post-impact error vanishes;
# `walkctl poincare` finds the fixed point on the section t = T/2 and its eigenvalues.
name: acrobot_multi_step
description: Acrobot, multi-step reference (4.2.1), analytical tracking (5.3), within the robot's 39 N m actuators.
robot: acrobot
trajectory: {kind: multi_step, step_length: 0.25, step_time: 0.7}
controller: analytical
observer: none
saturation: actuator
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 150}
expect:
  outcome: walks
  why: >-
    the multi-step reference is designed through the impact map, so the post-impact error vanishes and
    the walk converges to the stable fixed point of walkctl poincare (spectral radius 0.2816); the initial
    error asks 91.1 N m at t = 0, and clipped at the actuator's 39 N m (3 % of the first step's samples) the
    walk stays feasible. Unsaturated (saturation: none) it is not: 91.1 N m, and the foot slips (|T|/N 0.79).
