claim: On the same gait (D = 0.4 m, T = 0.8 s, Theta = 20) the multi-step reference walks.
where: Fig. 4.7, section 4.2.1
passage: To demonstrate the multi-step walking trajectory, this trajectory has been tuned and then tracked during 3 steps.
  The feedback control strategy described in [3] and in Chapter 5 later on was used. The corresponding simulations are
  shown in Figures 4.7a, b.
page: 40-45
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
