claim: The 4-link walks on its pseudo-passive reference, tracked through the embedding.
where: Figs. 4.13-4.14
chapter: 4
experiment: ../four_link_pseudo_passive.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 4.13-4.14: the 4-link walk'
verdict: reproduced
figure: positions_velocities
