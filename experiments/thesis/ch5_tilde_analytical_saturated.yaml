claim: The tilde analytical design walks the pseudo-passive reference within its torque limit.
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
verdict: differs
why: with +-15 N m it falls in step 2 (the singular set); our tilde design needs 38 N m on this reference (saturation
  study)
figure: torque
