# Output feedback (section 6.1.2): the high-gain observer measures q2 (encoder) and qd1 (gyroscope) and
# estimates eta = (gamma(q2), xi2, xi3, xi4); L~ is placed at (-1, -1.5, -2, -2.5) (times Theta = 20) with
# d11^-1 kept at its mean in (6.24). 20 % initial estimate error as in the thesis. The estimate peaks
# (|e4| reaches about 70 from 7) before it converges, the classic high-gain transient: with the designed
# analytical controller at Theta = 10, or without the torque limit, that peak throws the walk off in its
# first step. Theta = 5 with a 20 N m clip walks; so does the LMI design (lmi_prism) without a torque limit.
# Clipping the estimates the controller sees to the reference's range (the usual remedy for peaking) was tried
# and made every case tried fall, so it is not offered.
name: acrobot_high_gain_observer
description: Acrobot, pseudo-passive reference, analytical tracking (Theta 5) on high-gain-observer estimates, clip 20 N m.
robot: acrobot
trajectory: pseudo_passive
controller: {kind: analytical, theta: 5}
observer: {kind: high_gain, theta: 20, initial_error: 0.2}
saturation: {kind: clip, tau_max: 20}
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
poincare: {section: time, phase: 0.5, steps: 60}
expect:
  outcome: walks
  why: >-
    the high-gain estimate peaks after the start (|e4| about 70 from 7) and converges within the first
    step; the walk settles under the 20 N m limit.
