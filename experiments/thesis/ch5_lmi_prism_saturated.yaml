claim: The lmi prism design walks the pseudo-passive reference within its torque limit.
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
verdict: reproduced
