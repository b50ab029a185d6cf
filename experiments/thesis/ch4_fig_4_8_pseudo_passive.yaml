claim: 'On that gait the pseudo-passive reference''s tracking fails: the simulation crashes in the middle of the second
  step.'
where: Fig. 4.8, section 4.2.1
passage: For the sake of comparison, the feedback tracking of the pseudo-passive trajectory was simulated during 2 steps
  with the same control approach. ... the tracking algorithm is not able to minimize the initial error caused by the
  impact. As a consequence, the simulation crashes in the middle of the second step.
page: 40-45
chapter: 4
experiment: ../chapter4_pseudo_passive.yaml
check: walk
quantity: failure_step
judge:
  equals: 1.0
thesis: 'Fig. 4.8: the pseudo-passive walk fails in the middle of step 2'
verdict: differs
why: 'walks are judged by the feasibility verdict under the robot table''s actuator limits (39 N m, 17.9 rad/s, docs/feasibility.md):
  the first failure is the hip torque at t = 0 of step 1 (1183 N m against 39 N m), not mid-step 2; the walk itself falls
  in step 4 (hold: no impact, the step outlasts T; continue: it diverges) with a peak of 29.8 kN m. On the default gait
  (D = 0.25 m, T = 0.7 s) its Poincare map is stable (ch7_spectrum_pseudo_passive_analytical)'
figure: positions_velocities
reference_end: 'unknown: the thesis''s run ends at its crash in step 2, before the clock passes T'
