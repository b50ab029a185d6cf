claim: 'The 4-link''s pseudo-passive tracking fails: after the first impact the initial error is not minimized and the
  simulation crashes at the beginning of the second step.'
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
thesis: 'Figs. 4.13-4.14: two steps; the crash at the beginning of step 2'
verdict: differs
figure: positions_velocities
why: 'walkctl''s 4-link pseudo-passive walk does not crash: it walks 20 steps (150 in walkctl poincare) onto a periodic
  walk of its own, under both reference_end settings. The passage''s reason holds in part: the post-impact xi error is
  not minimized (about 2.06 after every impact, docs/four-link.md). A robot could not do the walk: its first failure
  is the hip torque at t = 0 of step 1 (582 N m against 39 N m), 1.42 kN m at its peak'
reference_end: the two settings agree
