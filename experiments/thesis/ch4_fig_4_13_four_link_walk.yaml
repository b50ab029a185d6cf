claim: The 4-link walks on its pseudo-passive reference, tracked through the embedding.
where: Figs. 4.13-4.14, section 4.2.2
passage: However, in simulations of pseudo-passive reference trajectory tracking in two steps, depicted in Figures 4.13a,
  b and 4.14a, b, one can see that after the impact the beginning of the 4-link trajectory is mapped far away from the
  beginning of the reference one and the tracking algorithm is not able to minimize the initial error caused by the impact
  and therefore the simulation crashes at the beginning of the second step.
page: 45-51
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
