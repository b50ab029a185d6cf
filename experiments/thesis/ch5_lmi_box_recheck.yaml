claim: 'The LMI design over the box polytope is feasible: every vertex''s closed loop decays.'
where: section 5.2, Fig. 5.1a
passage: Solving the resulting LMI with 8 constraints according to Figure 5.1a gives the state-feedback gain $K = 10^5
  \cdot (-3.5810, -1.8147, -0.1854, -0.0037)$.
page: 56-60
chapter: 5
experiment: ../chapter5_lmi_box.yaml
check: identity
identity: lmi_recheck
quantity: worst_margin
judge:
  below: 0.0
thesis: 'section 5.2: LMI on the vertices of the polytope of mu'
verdict: reproduced
