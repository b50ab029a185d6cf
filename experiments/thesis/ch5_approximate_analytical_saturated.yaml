claim: The approximate analytical design tracks the pseudo-passive reference for one step within +-10 N m (Fig. 5.13b).
where: Figs. 5.12-5.13, section 5.5
passage: Finally, the animation of corresponding Acrobot walking with torque saturation in the range ± 10 Nm is shown
  in Figure 5.13b.
page: 68-73
chapter: 5
experiment: ../chapter5_approximate_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.11-5.12: walks with +-10 N m'
verdict: not comparable
figure: torque
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such (the ordering of the designs''
  limits is judged in ch5_saturation_study); the thesis shows one step: ours, clipped at +-10 N m, walks 10 steps, feasibly;
  step 1 lands 21 ms late (the row''s step-1 numbers)'
