# Pseudo-passive 4-link step of section 4.1.2: the knees on the constraints (4.3), w_ref = 0.
# Project choices, picked by a scan (docs/four-link.md): D = 0.2 m, T = 0.5 s; the knees bent by
# 0.2 rad at both ends of the step, the stance knee bending a further 0.1 rad at mid-step and the
# swing knee 0.3 rad, so that the foot clears the ground. A scuffing step is rejected.
kind: pseudo_passive
step_length: 0.2     # m
step_time: 0.5       # s
constraints:
  stance_knee: {start: -0.2, bend: -0.1}   # rad
  swing_knee: {start: 0.2, bend: 0.3}      # rad
constraint_poles: [-20.0, -20.0]           # 1/s
require_clearance: true
