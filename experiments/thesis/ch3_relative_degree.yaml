claim: 'Delta_2 is not involutive: no output of relative degree 4, so the linearization is partial (order 3).'
where: section 3.1.2
chapter: 3
experiment: ../acrobot_multi_step.yaml
check: identity
identity: involutivity
quantity: delta2_involutive
judge:
  equals: 0.0
thesis: exact linearization of order 4 is impossible; partial of order 3
verdict: reproduced
