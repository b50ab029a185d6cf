claim: 'Output feedback: the 4-link walks on high-gain estimates of q1.'
where: section 6.1.3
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
