claim: 'The LMI design over the box polytope is feasible: every vertex''s closed loop decays.'
where: section 5.2, Fig. 5.1a
chapter: 5
experiment: ../chapter5_lmi_box.yaml
check: identity
identity: lmi_recheck
quantity: worst_margin
judge:
  below: 0.0
thesis: 'section 5.2: LMI on the vertices of the polytope of mu'
verdict: reproduced
