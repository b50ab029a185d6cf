# The thesis's reduced-observer experiment (section 6.1.1, Figs. 6.3-6.4): the pseudo-passive reference, the
# analytical law with the thesis's K~ = -(9, 6, 12, 8) at Theta = 20, the reduced observer with the thesis's
# k2 = k4 = 10 and a 50 % initial estimate error, no torque limit (the thesis gives none for this run).
name: acrobot_reduced_observer_pseudo_passive
description: Acrobot, pseudo-passive reference, analytical tracking (thesis K~, Theta 20) on reduced-observer estimates with the thesis gains k2 = k4 = 10.
robot: acrobot
trajectory: pseudo_passive
controller: {kind: analytical, gains: [-9.0, -6.0, -12.0, -8.0], theta: 20.0}
observer: {kind: reduced, k2: 10, k4: 10, initial_error: 0.5}
saturation: none
poincare: {section: time, phase: 0.5, steps: 60}
# The default simulation.reference_end (hold) makes this run fail: the controller's clock stops at T in the
# second step (it lasts longer than T) and with the clock held the swing foot never comes down (no impact
# within 2 T, foot 0.655 m high); on the reference's continuation (0.1.0's behaviour) it lands and walks.
# See docs/observers.md, "The controller past T".
simulation:
  steps: 20
  initial_error: {velocity: 0.05, position: 0.0}
  reference_end: continue
expect:
  outcome: infeasible
  violation: torque
  why: >-
    on the reference's continuation it walks 20 steps, unsaturated, with 9.8 kN m at the hip at the start of
    the first step (5.0, 2.0, 2.6 kN m in the next three), 250 times the Acrobot's 39 N m: not a walk a
    robot could do. Clipped at 39 N m (saturation: actuator) it slips at 0.18 s (|T|/N 0.601 > 0.6) and
    reaches the singular set in the first step; with reference_end: hold it stops after 1 step (no impact).
