claim: 'With the thesis''s gains and 50 % initial estimate error on the pseudo-passive reference, the tracking on the
  reduced observer''s estimates works (Fig. 6.3b: ''ability of the feedback tracking'').'
where: Figs. 6.3-6.4, section 6.1.1, the thesis's gains
passage: In Figure 6.3b one can see a time response of observed angular velocities and ability of the feedback tracking
  for observer gain $k_2 = 10$ and $k_4 = 10$. Initial errors of the observer, in $\tilde{\xi}_2, \tilde{\xi}_4$, are
  approximately 50% of real values ξ_2, ξ_4 . In Figure 6.4a one can see convergence of the estimated coordinates $\hat{\xi}_2,
  \hat{\xi}_4$ to real coordinates ξ_2, ξ_4 and time responses of errors of estimates e_2, e_4 .
page: 81-84
chapter: 6
experiment: ../acrobot_reduced_observer_pseudo_passive.yaml
check: walk
quick_steps: 3
quantity: failure_step
judge:
  equals: 1.0
thesis: pseudo-passive reference, K~ = -(9, 6, 12, 8), Theta = 20, k2 = k4 = 10, 50 % error
verdict: differs
reference_end: 'both: the thesis''s Fig. 6.4 shows one step up to T, which both settings run alike; with hold the walk
  has no impact in step 2, with continue (the experiment''s) it walks on'
quick: false
why: 'walks are judged by the feasibility verdict under the robot table''s actuator limits (39 N m, 17.9 rad/s, docs/feasibility.md):
  the first failure is the hip torque at t = 0 of step 1 (9.79 kN m against 39 N m); step 1 lasts 0.34 s longer than
  T with an RMS error of 1.22 rad over it; with reference_end: hold the walk has no impact in step 2, with continue it
  walks 20 steps'
