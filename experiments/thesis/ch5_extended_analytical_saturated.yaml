claim: The extended analytical design walks the pseudo-passive reference within its torque limit.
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
verdict: reproduced
