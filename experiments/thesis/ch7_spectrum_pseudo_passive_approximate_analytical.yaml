claim: The approximate analytical design on the pseudo-passive reference has a stable fixed point of the Poincare
  map (section 7.2's table).
where: section 7.2
chapter: 7
experiment: ../acrobot_pseudo_passive.yaml
check: poincare
overrides:
- controller=approximate_analytical
- saturation=none
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'approximate: stable (multi-step reference)'
verdict: reproduced
