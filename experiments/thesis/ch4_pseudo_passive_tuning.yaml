claim: The pseudo-passive reference (w_ref = 0) lands at T on the tuned xi2(0).
where: section 4.1.1
passage: The last initial condition for remaining coordinate $\xi_2(0)$ is tuned up numerically in a way the swing step
  finishes the step exactly on the ground.
page: 36-38
chapter: 4
experiment: ../acrobot_pseudo_passive.yaml
check: tune
quantity: landing_error
judge:
  below: 1.0e-09
thesis: 'section 4.1.1: xi2(0) chosen so that the step lands at T'
verdict: reproduced
