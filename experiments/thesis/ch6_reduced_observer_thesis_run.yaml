claim: 'Output feedback: pseudo-passive reference.'
where: section 6.1.1
chapter: 6
experiment: ../acrobot_reduced_observer_pseudo_passive.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: pseudo-passive reference, K~ = -(9, 6, 12, 8), Theta = 20, k2 = k4 = 10, 50 % error
verdict: reproduced
