# The thesis's reduced-observer setting (section 6.1.1): k2 = k4 = 10 and 50 % initial estimate error.
# With our robot (d11 about 3.5 kg m^2) e2 decays at only k2/d11 = 2.9 /s, so the controller acts on wrong
# rates for most of the first step. The LMI design (5.2) rides this out and walks 20 steps; the analytical
# designs (any Theta tried, 2 to 10), tilde_analytical and extended_analytical fall in the first two steps,
# and so does LMI with a 20 N m clip (a scan, see the closing note of the observers issue).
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
