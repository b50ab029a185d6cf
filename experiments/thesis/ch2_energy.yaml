claim: The Euler-Lagrange swing model conserves energy when no torque acts.
where: (2.3), section 2.1
passage: First, define Lagrangian $\mathcal{L}(q, \dot{q})$ given by the difference between kinetic \mathcal{K} and potential
  \mathcal{P} energy of the modelled mechanical system
page: '11'
chapter: 2
experiment: ../acrobot_multi_step.yaml
check: identity
identity: energy_zero_torque
quantity: relative_drift
judge:
  below: 1.0e-09
thesis: (2.7) from the Lagrangian; energy is conserved without input
verdict: reproduced
