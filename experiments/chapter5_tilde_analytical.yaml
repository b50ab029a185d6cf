# Chapter 5, Figs. 5.14-5.15: the tilde_analytical design tracks the pseudo-passive reference from a 5 % initial
# velocity error, with the torque limit the thesis uses for it (+/-15 N m).  'walkctl simulate' also
# runs the walk without the limit, and 'walkctl report' draws both.
name: chapter5_tilde_analytical
description: tilde_analytical design (Chapter 5), pseudo-passive reference, +/-15 N m, compared with no saturation.
robot: acrobot
trajectory: pseudo_passive
controller: tilde_analytical
observer: none
saturation: {kind: clip, tau_max: 15.0}
simulation:
  steps: 10
  initial_error: {velocity: 0.05, position: 0.0}
expect:
  outcome: falls
  steps_walked: 1
  status: singular
  why: >-
    the tilde design needs 38.0 N m to walk 20 steps on this reference (walkctl saturation-study),
    against the thesis's 15 N m: clipped at 15 N m the state reaches the singular set in the second
    step. Unsaturated it walks, with 314 N m at its peak.
