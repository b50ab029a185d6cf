claim: The lmi box design walks the pseudo-passive reference within its torque limit.
where: Figs. 5.2-5.3, section 5.2
passage: The initial torque as a result of quite large gain is unrealistic for the “real” model of Acrobot, so, a saturation
  limit in the range ± 25 Nm is used, see Figure 5.3a. ... Experimentally, the saturation limit could not be further
  lowered without losing the stable tracking.
page: 56-60
chapter: 5
experiment: ../chapter5_lmi_box.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'Figs. 5.2-5.3: walks with +-25 N m'
verdict: reproduced
