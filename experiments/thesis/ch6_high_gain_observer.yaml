claim: 'Output feedback: the high-gain observer''s estimates converge.'
where: section 6.1.2, Figs. 6.5-6.6
chapter: 6
experiment: ../acrobot_high_gain_observer.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: the high-gain observer's estimates converge
verdict: reproduced
