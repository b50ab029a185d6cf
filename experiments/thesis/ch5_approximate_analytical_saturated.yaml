claim: The approximate analytical design walks the pseudo-passive reference within its torque limit.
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
verdict: reproduced
figure: torque
