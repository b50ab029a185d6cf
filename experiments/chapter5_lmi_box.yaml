# Chapter 5, Figs. 5.2-5.3: the lmi_box design tracks the pseudo-passive reference from a 5 % initial
# velocity error, with the torque limit the thesis uses for it (+/-25 N m).  'walkctl simulate' also
# runs the walk without the limit, and 'walkctl report' draws both.
name: chapter5_lmi_box
description: lmi_box design (Chapter 5), pseudo-passive reference, +/-25 N m, compared with no saturation.
robot: acrobot
trajectory: pseudo_passive
controller: lmi_box
observer: none
saturation: {kind: clip, tau_max: 25.0}
simulation:
  steps: 10
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: walks
  why: >-
    the lowest limit with which this design walks 20 steps on this reference is 9.25 N m (walkctl
    saturation-study), below the 25 N m used here.
