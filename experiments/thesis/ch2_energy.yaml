claim: The Euler-Lagrange swing model conserves energy when no torque acts.
where: (2.7), section 2.1
chapter: 2
experiment: ../acrobot_multi_step.yaml
check: identity
identity: energy_zero_torque
quantity: relative_drift
judge:
  below: 1.0e-09
thesis: (2.7) from the Lagrangian; energy is conserved without input
verdict: reproduced
