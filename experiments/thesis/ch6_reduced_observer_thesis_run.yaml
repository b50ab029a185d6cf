claim: 'With the thesis''s gains (K~ = -(9, 6, 12, 8), Theta = 20, k2 = k4 = 10) and 50 % initial estimate error on the
  pseudo-passive reference, the reduced observer''s estimates converge within the first step: the xi estimate error at
  T below 5 % of its value at 0.'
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
quantity: estimate_decay
judge:
  below: 0.05
thesis: pseudo-passive reference, K~ = -(9, 6, 12, 8), Theta = 20, k2 = k4 = 10, 50 % error
verdict: reproduced
reference_end: 'both: the thesis''s Fig. 6.4 shows one step up to T, which both settings run alike; with hold the walk
  has no impact in step 2, with continue (the experiment''s) it walks on'
