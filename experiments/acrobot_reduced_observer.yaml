# Output feedback (section 6.1.1): the reduced observer estimates xi2, xi4 from q1 (laser triangulation,
# (6.5)) and q2 (encoder); the controller uses qd_hat = Phi_2^-1 (xi2_hat, xi4_hat). 50 % initial estimate
# error as in the thesis. With our robot d11 is about 3.5 kg m^2, so the thesis gains k2 = k4 = 10 make e2
# decay at only k2/d11 = 2.9 /s and the walk falls in its third step
# (experiments/acrobot_reduced_observer_thesis_gains.yaml); k2 = k4 = 30 walks. The estimate is mapped
# through every impact by the impact map; `walkctl poincare` includes the observer state in the section.
name: acrobot_reduced_observer
description: Acrobot, multi-step reference, analytical tracking (Theta 5) on reduced-observer estimates, clip 20 N m.
robot: acrobot
trajectory: multi_step
controller: {kind: analytical, theta: 5}
observer: {kind: reduced, k2: 30, k4: 30, initial_error: 0.5}
saturation: {kind: clip, tau_max: 20}
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 60}
expect:
  outcome: walks
  why: >-
    with the designed observer gains the estimate converges within the first step and the analytical law
    walks under the 20 N m limit.
