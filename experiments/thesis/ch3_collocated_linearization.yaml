claim: Spong's collocated feedback (3.16) makes the Acrobot's actuated angle a double integrator, q2'' = v, with q1''
  = J(q) v + R(q, qd) (3.17).
where: (3.16)-(3.17), section 3.1.2
passage: To sum up, it was shown in [117] that 2-DOF underactuated systems with input τ_2 collocated with an output $y
  = q_2$ can be partially linearized by the feedback
page: 26-27
chapter: 3
experiment: ../acrobot_multi_step.yaml
check: identity
identity: collocated
quantity: error
judge:
  below: 1.0e-09
thesis: '(3.16)-(3.17): q2'''' = v, q1'''' = J v + R with J = -d12/d11, R = -f1/d11'
verdict: reproduced
