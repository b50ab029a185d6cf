# Chapter 5, Figs. 5.4-5.5: the lmi_prism design tracks the pseudo-passive reference from a 5 % initial
# velocity error, with the torque limit the thesis uses for it (+/-10 N m).  'walkctl simulate' also
# runs the walk without the limit, and 'walkctl report' draws both.
name: chapter5_lmi_prism
description: lmi_prism design (Chapter 5), pseudo-passive reference, +/-10 N m, compared with no saturation.
robot: acrobot
trajectory: pseudo_passive
controller: lmi_prism
observer: none
saturation: {kind: clip, tau_max: 10.0}
simulation:
  steps: 10
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: walks
  why: >-
    the lowest limit with which this design walks 20 steps on this reference is 8.08 N m (walkctl
    saturation-study), below the thesis's 10 N m.
