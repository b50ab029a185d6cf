claim: 'Delta_2 is not involutive: no output of relative degree 4, so the linearization is partial (order 3).'
where: section 3.1.1
passage: Using Theorem 3.1.3 one can see that the involutivity of $\Delta_1(x)$ actually guarantees the partial exact
  linearization of Acrobot of order 3. Moreover, one can see that $\Delta_2(x)$ is not involutive.
page: 24-26
chapter: 3
experiment: ../acrobot_multi_step.yaml
check: identity
identity: involutivity
quantity: delta2_involutive
judge:
  equals: 0.0
thesis: exact linearization of order 4 is impossible; partial of order 3
verdict: reproduced
