claim: 'The reduced observer''s estimates converge to the state within the first step (walkctl''s designed gains k2 =
  k4 = 30, on the multi-step reference): the xi estimate error at T below 5 % of its value at 0.'
where: Figs. 6.3-6.4, section 6.1.1
passage: In Figure 6.4a one can see convergence of the estimated coordinates $\hat{\xi}_2, \hat{\xi}_4$ to real coordinates
  ξ_2, ξ_4 and time responses of errors of estimates e_2, e_4 .
page: 81-84
chapter: 6
experiment: ../acrobot_reduced_observer.yaml
check: walk
quick_steps: 3
quantity: estimate_decay
judge:
  below: 0.05
thesis: the reduced observer's estimates converge and the walk continues
verdict: reproduced
