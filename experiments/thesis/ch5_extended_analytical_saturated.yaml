claim: The extended analytical design tracks the pseudo-passive reference for one step within +-15 N m (Fig. 5.11b).
where: Figs. 5.10-5.11, section 5.4
passage: Finally, the animation of corresponding Acrobot walking with torque saturation in the range $\pm 15\text{Nm}$
  is shown in Figure 5.11b.
page: 62-68
chapter: 5
experiment: ../chapter5_extended_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.9-5.10: walks with +-15 N m'
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such (the ordering of the designs''
  limits is judged in ch5_saturation_study); the thesis shows one step: ours, clipped at +-15 N m, walks 10 steps, feasibly;
  step 1 lands 3 ms early (the row''s step-1 numbers)'
