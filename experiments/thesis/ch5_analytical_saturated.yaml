claim: The analytical design walks the pseudo-passive reference within its torque limit.
where: Figs. 5.7-5.8
chapter: 5
experiment: ../chapter5_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.7-5.8: walks with +-10 N m'
verdict: differs
why: with our robot and designed gains the +-10 N m walk falls in step 3 (the singular set); the unsaturated walk
  walks
figure: torque
