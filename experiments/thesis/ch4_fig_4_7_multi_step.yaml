claim: On the same gait (D = 0.4 m, T = 0.8 s, Theta = 20) the multi-step reference walks.
where: Figs. 4.7-4.8
chapter: 4
experiment: ../chapter4_multi_step.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 4.7-4.8: the multi-step walk converges'
verdict: reproduced
figure: positions_velocities
