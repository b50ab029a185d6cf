claim: On that gait the pseudo-passive reference fails.
where: Fig. 4.8, section 4.2.1
passage: For the sake of comparison, the feedback tracking of the pseudo-passive trajectory was simulated during 2 steps
  with the same control approach. ... the tracking algorithm is not able to minimize the initial error caused by the
  impact. As a consequence, the simulation crashes in the middle of the second step.
page: 40-45
chapter: 4
experiment: ../chapter4_pseudo_passive.yaml
check: walk
quantity: outcome
judge:
  expect: true
thesis: 'Fig. 4.8: the pseudo-passive walk fails in the middle of step 2'
verdict: differs
why: it fails too, but in step 4 (no impact, the step outlasts T) with Theta = 20 (step 3 with Theta = 10), not mid-step
  2; on the default gait (D = 0.25 m, T = 0.7 s) it is stable (ch7_poincare_pseudo_passive)
figure: positions_velocities
