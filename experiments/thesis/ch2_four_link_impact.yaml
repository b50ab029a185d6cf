claim: The 4-link's impact and relabeling keep the angular momentum about the landing foot.
where: (2.36), section 2.2
passage: 'The impact model introduced in [49] is derived here under the following hypotheses that imply that the total
  angular momentum is conserved:'
page: 17-21
chapter: 2
experiment: ../four_link_pseudo_passive.yaml
check: identity
identity: impact_momentum
quantity: relabeled
judge:
  below: 1.0e-10
thesis: 'section 2.1.2: the 4-link with knees, same impact model'
verdict: reproduced
