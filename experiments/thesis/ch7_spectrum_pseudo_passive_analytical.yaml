claim: The analytical design on the pseudo-passive reference has a stable fixed point of the Poincare map (section
  7.2's table).
where: section 7.2
chapter: 7
experiment: ../acrobot_pseudo_passive.yaml
check: poincare
overrides:
- controller=analytical
- saturation=none
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'analytical, K~ = -(9, 6, 12, 8), Theta = 15: eig = [0.6456, 0.5514, 0.0153, -0.0021] (multi-step reference)'
verdict: reproduced
