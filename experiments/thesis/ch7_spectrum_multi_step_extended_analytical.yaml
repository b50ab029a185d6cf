claim: The extended analytical design on the multi-step reference has a stable fixed point of the Poincare map (section
  7.2's table).
where: section 7.2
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
