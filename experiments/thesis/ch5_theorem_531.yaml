claim: The analytical design's conditions (5.19)-(5.20) hold on the multi-step reference.
where: section 5.7, Fig. 5.16b, Theorem 5.3.1
passage: Conditions and requirements given by theorems and tracking techniques presented in this chapter are fulfilled
  by functions $\mu_{123}(t)$ depicted in Figures 5.16a, b and 5.17a, b.
page: 76-78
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
