# Cyclic multi-step step of section 4.2.1 (w_ref = a + b t).  D and T are project choices.
kind: multi_step
step_length: 0.25    # m
step_time: 0.7       # s
