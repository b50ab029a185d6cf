# Chapter 5, Figs. 5.7-5.8: the analytical design tracks the pseudo-passive reference from a 5 % initial
# velocity error, with the torque limit the thesis uses for it (+/-10 N m).  'walkctl simulate' also
# runs the walk without the limit, and 'walkctl report' draws both.
name: chapter5_analytical
description: analytical design (Chapter 5), pseudo-passive reference, +/-10 N m, compared with no saturation.
robot: acrobot
trajectory: pseudo_passive
controller: analytical
observer: none
saturation: {kind: clip, tau_max: 10.0}
simulation:
  steps: 10
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: falls
  steps_walked: 2
  status: singular
  why: >-
    the lowest limit with which the analytical design walks 20 steps on this reference is 10.22 N m
    (walkctl saturation-study), just above the thesis's 10 N m: clipped at 10 N m the state reaches
    the singular set in the third step. The unsaturated walk that simulate also runs walks.
