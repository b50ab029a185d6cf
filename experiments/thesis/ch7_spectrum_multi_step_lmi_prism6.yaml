claim: The lmi prism6 design on the multi-step reference has a stable fixed point of the Poincare map (section 7.2's
  table).
where: section 7.2
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=lmi_prism6
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'LMI on the 6-vertex prism: stable'
verdict: reproduced
