claim: The analytical design walks the pseudo-passive reference within its torque limit.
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
verdict: differs
why: with our robot and designed gains the +-10 N m walk falls in step 3 (the singular set); the unsaturated walk walks
figure: torque
