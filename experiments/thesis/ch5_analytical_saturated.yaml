claim: The analytical design tracks the pseudo-passive reference for one step within +-10 N m (Fig. 5.8b).
where: Figs. 5.7-5.8, section 5.3
passage: To track the above pseudo-passive reference trajectory, Theorem 5.3.1 is used with gains $\tilde{K} = -(9, 6,
  12, 8)$ and with the “amplifying” parameter $\Theta = 20$. ... Finally, an animation of corresponding Acrobot walking
  with torque saturation in the range $\pm 10\text{Nm}$ is shown in Figure 5.8b.
page: 60-62
chapter: 5
experiment: ../chapter5_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.7-5.8: walks with +-10 N m'
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such (the ordering of the designs''
  limits is judged in ch5_saturation_study); the thesis shows one step: ours, clipped at +-10 N m, falls in step 3 (the
  singular set); step 1 lands 61 ms late (the row''s step-1 numbers)'
figure: torque
