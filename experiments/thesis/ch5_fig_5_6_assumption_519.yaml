claim: 'On the pseudo-passive reference the assumption (5.19) of Theorem 5.3.1 holds: mu_2 + mu_1 mu_3 - mu_3'' stays
  within positive bounds, 0 < M_2 (Fig. 5.6).'
where: Fig. 5.6, Theorem 5.3.1, (5.19)
passage: The computation and analytical analysis of the expression $\mu_2(t) + \mu_1(t)\mu_3(t) - \dot{\mu}_3(t)$ is
  laborious, nevertheless, numerical computation, depicted in Figure 5.6 shows that the assumption of Theorem 5.3.1 regarding
  limits of that expression is nicely satisfied.
page: 60-62
chapter: 5
experiment: ../acrobot_pseudo_passive.yaml
check: identity
identity: theorem_531
overrides:
- 'controller={"kind": "analytical", "gains": [-9.0, -6.0, -12.0, -8.0], "theta": 20.0}'
quantity: holds_519
judge:
  equals: 1.0
thesis: 'Fig. 5.6: the assumption holds on the pseudo-passive reference'
verdict: reproduced
