claim: The pseudo-passive reference (w_ref = 0) lands at T on the tuned xi2(0).
where: section 4.1.1
chapter: 4
experiment: ../acrobot_pseudo_passive.yaml
check: tune
quantity: landing_error
judge:
  below: 1.0e-09
thesis: 'section 4.1.1: xi2(0) chosen so that the step lands at T'
verdict: reproduced
