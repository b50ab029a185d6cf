# The thesis's reduced-observer setting (section 6.1.1): k2 = k4 = 10 and 50 % initial estimate error, here on
# the multi-step reference. With our robot (d11 about 3.5 kg m^2) e2 decays at only k2/d11 = 2.9 /s, so the
# controller acts on wrong rates for most of the first step, and steps last up to 1.25 T. The LMI design
# (5.2) walks 20 steps (peak 180 N m, unsaturated). With the controller's clock held
# from 1.05 T (simulation.reference_end: hold, the default) the analytical design at Theta = 5, 10 and 20 and
# tilde_analytical walk 20 steps too (peaks 198, 1110, 7940 and 2770 N m); extended_analytical and
# approximate_analytical reach the singular set in the first step. On the reference's continuation past T
# (reference_end: continue, walkctl 0.1.0) every analytical design falls within two steps: there
# mu_bar2 = mu2 + mu1 mu3 - mu3' crosses zero near 1.13 T (docs/observers.md, "The controller past T").
name: acrobot_reduced_observer_thesis_gains
description: Acrobot, multi-step reference, LMI tracking (5.2) on reduced-observer estimates with the thesis gains k2 = k4 = 10.
robot: acrobot
trajectory: multi_step
controller: lmi_prism
observer: {kind: reduced, k2: 10, k4: 10, initial_error: 0.5}
saturation: none
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 60}
expect:
  outcome: infeasible
  violation: torque
  why: >-
    the LMI design (5.2) rides out the slow decay of e2 (k2/d11 = 2.9 /s) and walks 20 steps, unsaturated,
    but asks 122.5 N m at t = 0 (190.8 N m at its peak) of a 39 N m actuator, and its stance foot slips
    (|T|/N up to 13.5 > 0.6). Clipped at 39 N m it still walks 20 steps, and slips by a hair at 0.18 s
    (|T|/N 0.6001 > 0.6).
