# Pseudo-passive step of the 5-link (RABBIT, configs/robots/five_link.yaml) on its generalized Acrobot:
# the knees and the torso on constraints of the family (4.3), w_ref = 0 (section 4.1.1 on section 3.2).
# Project choices, picked by a scan over D, T, the knee bends and the lean (the thesis has no 5-link):
# D = 0.3 m, T = 0.6 s; knees bent by 0.2 rad at both ends, the stance knee a further 0.1 rad and the
# swing knee 0.5 rad at mid-step; the torso leaning 0.05 rad forward at the start. A scuffing step is
# rejected.
kind: pseudo_passive
step_length: 0.3     # m
step_time: 0.6       # s
constraints:
  stance_knee: {start: -0.2, bend: -0.1}   # rad
  swing_knee: {start: 0.2, bend: 0.5}      # rad
  torso: {absolute: 0.05, bend: 0.0}       # rad, the torso's angle from the vertical, forward positive
constraint_poles: [-20.0, -20.0]           # 1/s
require_clearance: true
