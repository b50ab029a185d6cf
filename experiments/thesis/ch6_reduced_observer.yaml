claim: 'Output feedback: the reduced observer''s estimates converge and the walk continues.'
where: section 6.1.1, Figs. 6.3-6.4
chapter: 6
experiment: ../acrobot_reduced_observer.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: the reduced observer's estimates converge and the walk continues
verdict: reproduced
