claim: The tilde analytical design on the multi-step reference has a stable fixed point of the Poincare map (section
  7.2's table).
where: section 7.2 (yet another analytical design)
passage: One can see that the Poincaré test of stability is fulfilled, therefore, Acrobot walking controlled using the
  yet another analytical design approach is stable.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=tilde_analytical
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'tilde: stable'
verdict: reproduced
