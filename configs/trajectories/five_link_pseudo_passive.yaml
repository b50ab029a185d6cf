# Pseudo-passive step of the 5-link (RABBIT, configs/robots/five_link.yaml) on its generalized Acrobot:
# the knees and the torso on constraints of the family (4.3), w_ref = 0 (section 4.1.1 on section 3.2).
# Project choices, picked by a scan of 123 settings over D, T, the knee bends, the lean, Theta and the
# constraint poles (the thesis has no 5-link; docs/four-link.md, "The 5-link"): D = 0.35 m, T = 0.64 s;
# the stance knee bent by 0.2 rad, the swing knee by 0.2 rad at both ends and a further 0.5 rad at
# mid-step; the torso leaning 0.05 rad forward. T sits where the impact nearly keeps the reference's
# angular momentum xi2 (at D = 0.3 m the mismatch is +3.4 at T = 0.6 s and -1.2 at 0.65 s).
# A scuffing step is rejected.
kind: pseudo_passive
step_length: 0.35    # m
step_time: 0.64      # s
constraints:
  stance_knee: {start: -0.2, bend: 0.0}    # rad
  swing_knee: {start: 0.2, bend: 0.5}      # rad
  torso: {absolute: 0.05, bend: 0.0}       # rad, the torso's angle from the vertical, forward positive
constraint_poles: [-20.0, -20.0]           # 1/s
require_clearance: true
