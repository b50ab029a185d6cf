claim: 'Under the robot''s actuator limits (saturation: actuator, 39 N m), the 4-link''s pseudo-passive tracking fails:
  the simulation crashes at the beginning of the second step.'
where: Figs. 4.13-4.14, section 4.2.2, clipped at the actuator limits
passage: However, in simulations of pseudo-passive reference trajectory tracking in two steps, depicted in Figures 4.13a,
  b and 4.14a, b, one can see that after the impact the beginning of the 4-link trajectory is mapped far away from the
  beginning of the reference one and the tracking algorithm is not able to minimize the initial error caused by the impact
  and therefore the simulation crashes at the beginning of the second step.
page: 45-51
chapter: 4
experiment: ../four_link_pseudo_passive.yaml
check: walk
quick_steps: 3
quantity: failure_step
judge:
  equals: 1.0
thesis: 'Figs. 4.13-4.14: the crash at the beginning of step 2 (the thesis states no torque limit for these runs)'
verdict: differs
reference_end: the two settings agree
overrides:
- saturation=actuator
quick: false
why: 'clipped at the robot''s 39 N m the walk falls in step 2, as in the thesis, but late in it (0.715 s into it, T =
  0.5 s), not at its beginning, and the feasibility verdict''s first failure comes earlier: the stance foot''s friction
  ratio at t = 0 of step 1 (0.6075 against 0.6), then the joint range and rate; unclipped it walks (ch4_fig_4_13_four_link_walk)'
