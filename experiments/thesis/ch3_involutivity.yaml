claim: Delta_1 = span{g, [f, g]} is involutive, so the Acrobot has a linearizing output of relative degree 3.
where: (3.8), section 3.1.1
passage: So that the distribution $\Delta_1(x)$ is, indeed, involutive.
page: 24-26
chapter: 3
experiment: ../acrobot_multi_step.yaml
check: identity
identity: involutivity
quantity: delta1_involutive
judge:
  equals: 1.0
thesis: '(3.8): [g, [f, g]] in span{g, [f, g]}'
verdict: reproduced with a correction
correction: '(3.8): the coefficient of [g, [f, g]] has the opposite sign'
