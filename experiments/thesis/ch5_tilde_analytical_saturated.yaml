claim: The tilde analytical design tracks the pseudo-passive reference for one step within +-15 N m (Fig. 5.15b).
where: Figs. 5.14-5.15, section 5.6
passage: Finally, the animation of corresponding Acrobot walking with torque saturation in the range $\pm 15\text{Nm}$
  is shown in Figure 5.15b.
page: 73-76
chapter: 5
experiment: ../chapter5_tilde_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.14-5.15: walks with +-15 N m'
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such (the ordering of the designs''
  limits is judged in ch5_saturation_study); the thesis shows one step: ours, clipped at +-15 N m, falls in step 2 (hold;
  in step 1 with continue); step 1 lands 173 ms late (the row''s step-1 numbers)'
figure: torque
