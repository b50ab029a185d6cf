claim: On the gait of Figs. 4.7-4.8 (D = 0.4 m, T = 0.8 s, the thesis's K~ and Theta = 20, 5 % initial velocity error)
  the multi-step reference is tracked through the impacts, where the pseudo-passive one fails.
where: Fig. 4.7, section 4.2.1
passage: To demonstrate the multi-step walking trajectory, this trajectory has been tuned and then tracked during 3 steps.
  The feedback control strategy described in [3] and in Chapter 5 later on was used. The corresponding simulations are
  shown in Figures 4.7a, b.
page: 40-45
chapter: 4
experiment: ../chapter4_multi_step.yaml
check: walk
quick_steps: 3
quantity: failure_step
judge:
  equals: 1.0
thesis: 'Figs. 4.7-4.8: the multi-step walk converges'
verdict: differs
figure: positions_velocities
why: 'walks are judged by the feasibility verdict under the robot table''s actuator limits (39 N m, 17.9 rad/s, docs/feasibility.md):
  the multi-step walk completes its 5 steps (the thesis shows 3), but a robot could not do it: the hip asks 956 N m at
  t = 0 of step 1 against 39 N m (the thesis''s Theta = 20 on the 5 % error); as a comparison it holds: the multi-step
  walk completes its steps (step 1 lands 3.1 ms early) where the pseudo-passive one falls (ch4_fig_4_8_pseudo_passive)'
