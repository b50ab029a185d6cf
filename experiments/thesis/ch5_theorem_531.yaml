claim: The analytical design's conditions (5.19)-(5.20) hold on the multi-step reference.
where: Theorem 5.3.1, (5.19)-(5.20)
chapter: 5
experiment: ../acrobot_multi_step.yaml
check: identity
identity: theorem_531
quantity: holds
judge:
  equals: 1.0
thesis: Theorem 5.3.1
verdict: reproduced with a correction
correction: 'Theorem 5.3.1: lambda^3 - K4 lambda^2 - K3 lambda - K2 Hurwitz'
