# Section 7.2's analytic stability test (7.5)-(7.10) for the extended design (Theorem 5.4.1) on the multi-step
# reference: the monodromy of the error dynamics through one step and the impact. As printed, (7.9) omits that
# the impact time moves with the error; with the saltation projection S = I - xi' grad h / (grad h xi') between
# X^-1(T) Phi(T) X(0) and the impact's Jacobian (docs/thesis-corrections.md), the analytic eigenvalues equal
# the numeric Poincare map's. `walkctl poincare` prints both tests and the numeric map.
name: chapter7_analytic_test
description: Acrobot, multi-step reference, extended analytical design; analytic test (7.5)-(7.10) against the numeric Poincare map.
robot: acrobot
trajectory: {kind: multi_step, step_length: 0.25, step_time: 0.7}
controller: extended_analytical
observer: none
saturation: none
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 60, analytic_test: true}
expect:
  outcome: infeasible
  violation: torque
  why: >-
    the extended design makes the error dynamics linear and time-invariant along the multi-step reference,
    and the walk converges to the stable fixed point whose spectrum the analytic test reproduces; unsaturated,
    as the analysis of (7.5)-(7.10) assumes, its initial error asks 51.8 N m at t = 0 of the 39 N m
    actuator. Clipped at 39 N m (saturation: actuator) it walks the 20 steps feasibly.
