claim: The rigid impact keeps the angular momentum about the landing foot.
where: (2.27), (2.36), section 2.2
passage: 'The impact model introduced in [49] is derived here under the following hypotheses that imply that the total
  angular momentum is conserved:'
page: 17-21
chapter: 2
experiment: ../acrobot_multi_step.yaml
check: identity
identity: impact_momentum
quantity: impact
judge:
  below: 1.0e-10
thesis: '(2.36): impulsive impact with the extended inertia matrix (2.27)'
verdict: reproduced with a correction
correction: '(2.27): signs of the coupling entries of D_e'
