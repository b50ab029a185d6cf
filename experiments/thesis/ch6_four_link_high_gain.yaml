claim: 'Output feedback: the 4-link walks on high-gain estimates of q1.'
where: section 6.1.3
passage: This observer is based on the original high gain observer for Acrobot and by virtue of embedding method it is
  simply extended and used in an application of feedback tracking of a reference trajectory without the underactuated
  angle q_1 measurement.
page: 88-89
chapter: 6
experiment: ../four_link_high_gain_observer.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: the 4-link walks on high-gain estimates of q1
verdict: reproduced with a correction
correction: 'section 6.1.3: the observer''s model with the robot''s dynamics off the knee constraints'
