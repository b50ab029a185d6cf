# Pseudo-passive step of section 4.1.1 (w_ref = 0).  D and T are project choices.
kind: pseudo_passive
step_length: 0.25    # m
step_time: 0.7       # s
