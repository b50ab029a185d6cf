claim: The lmi box design tracks the pseudo-passive reference for one step within +-25 N m (Fig. 5.3b).
where: Figs. 5.2-5.3, section 5.2
passage: The initial torque as a result of quite large gain is unrealistic for the “real” model of Acrobot, so, a saturation
  limit in the range ± 25 Nm is used, see Figure 5.3a. ... Experimentally, the saturation limit could not be further
  lowered without losing the stable tracking.
page: 56-60
chapter: 5
experiment: ../chapter5_lmi_box.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.2-5.3: walks with +-25 N m'
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such (the ordering of the designs''
  limits is judged in ch5_saturation_study); the thesis shows one step: ours, clipped at +-25 N m, walks 10 steps, feasibly;
  step 1 lands 5 ms early, within -13..11.2 N m (the row''s step-1 numbers)'
