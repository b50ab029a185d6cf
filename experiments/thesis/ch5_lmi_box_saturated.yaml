claim: The lmi box design walks the pseudo-passive reference within its torque limit.
where: Figs. 5.2-5.3
chapter: 5
experiment: ../chapter5_lmi_box.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.2-5.3: walks with +-25 N m'
verdict: reproduced
