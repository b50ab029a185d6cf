# Chapter 5, Figs. 5.10-5.11: the extended_analytical design tracks the pseudo-passive reference from a 5 % initial
# velocity error, with the torque limit the thesis uses for it (+/-15 N m).  'walkctl simulate' also
# runs the walk without the limit, and 'walkctl report' draws both.
name: chapter5_extended_analytical
description: extended_analytical design (Chapter 5), pseudo-passive reference, +/-15 N m, compared with no saturation.
robot: acrobot
trajectory: pseudo_passive
controller: extended_analytical
observer: none
saturation: {kind: clip, tau_max: 15.0}
simulation:
  steps: 10
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: walks
  why: >-
    the lowest limit with which this design walks 20 steps on this reference is 9.83 N m (walkctl
    saturation-study), below the 15 N m used here.
