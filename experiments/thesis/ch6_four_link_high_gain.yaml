claim: The 4-link tracks its reference on high-gain estimates, without measuring q1.
where: section 6.1.3
passage: This observer is based on the original high gain observer for Acrobot and by virtue of embedding method it is
  simply extended and used in an application of feedback tracking of a reference trajectory without the underactuated
  angle q_1 measurement.
page: 88-89
chapter: 6
experiment: ../four_link_high_gain_observer.yaml
check: walk
quick_steps: 3
quantity: failure_step
judge:
  equals: 1.0
thesis: the 4-link walks on high-gain estimates of q1
verdict: differs
correction: 'section 6.1.3: the observer''s model with the robot''s dynamics off the knee constraints'
why: 'walks are judged by the feasibility verdict under the robot table''s actuator limits (39 N m, 17.9 rad/s, docs/feasibility.md):
  the walk completes 20 steps on the estimates, but a robot could not do it: the hip asks 107 N m at t = 0 of step 1
  against 39 N m (1.55 kN m at its peak)'
