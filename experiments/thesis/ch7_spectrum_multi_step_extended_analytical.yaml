claim: The extended analytical design on the multi-step reference has a stable fixed point of the Poincare map (section
  7.2's table).
where: section 7.2 (extended analytical design)
passage: For feedback gains $K = -10^6 \cdot [1.2150, 0.1688, 0.0079, 0.0002]$ the degree of eigenvalues of the matrix
  $e(T^+)$ is less than 10^{-3} , therefore, using this feedback approach Acrobot walking is stable and it converges
  to the stable walking cycle. ... The Poincaré test gives eigenvalues, indeed, inside the unit circle.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=extended_analytical
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'extended: stable by the analytic test (7.5)-(7.10)'
verdict: reproduced
