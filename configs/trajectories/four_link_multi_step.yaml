# The nearest faithful variant of the 4-link multi-step gait (section 4.2.2). The thesis's design, with the
# knee end slopes of (4.27)-(4.28), meets alpha = 0 inside every step for every parameter set tried
# (docs/four-link.md). Here the knees keep the zero end slopes of (4.3) (cyclic_constraints: false) and the
# multi-step design (4.2.1) is applied to the embedded Acrobot, so that its coordinates repeat through the
# impact map of the embedding, while the knee loop absorbs the knee-velocity jump the real impact causes.
# Same geometry as four_link_pseudo_passive: D = 0.2 m, T = 0.5 s, knees bent 0.2 rad at both ends, the
# stance knee bending 0.1 rad further and the swing knee 0.3 rad at mid-step.
kind: multi_step
cyclic_constraints: false
step_length: 0.2     # m
step_time: 0.5       # s
constraints:
  stance_knee: {start: -0.2, bend: -0.1}   # rad
  swing_knee: {start: 0.2, bend: 0.3}      # rad
constraint_poles: [-20.0, -20.0]           # 1/s
require_clearance: true
