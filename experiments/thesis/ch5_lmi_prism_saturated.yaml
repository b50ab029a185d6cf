claim: The lmi prism design tracks the pseudo-passive reference for one step within +-10 N m (Fig. 5.5b).
where: Figs. 5.4-5.5, section 5.2
passage: Convergence is very good now and the saturation limit in the range ± 10 Nm now ensures a realistic imple-
page: 56-60
chapter: 5
experiment: ../chapter5_lmi_prism.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.4-5.5: walks with +-10 N m'
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such (the ordering of the designs''
  limits is judged in ch5_saturation_study); the thesis shows one step: ours, clipped at +-10 N m, walks 10 steps, feasibly;
  step 1 lands 1.4 ms early (the row''s step-1 numbers)'
