claim: The approximate analytical design on the multi-step reference has a stable fixed point of the Poincare map (section
  7.2's table).
where: section 7.2 (approximate analytical design)
passage: To track the multi-step walking reference trajectory by Acrobot using the approximate analytical tracking technique
  described in Section 5.5, the feedback gain $K = -10^5 \times [5.2958, 2.9152, 0.4415, 0.0145]$ is used. ... One can
  see that the Poincaré test of stability is fulfilled, therefore, Acrobot walking controlled using the approximate analytical
  design approach is stable.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=approximate_analytical
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'approximate: stable'
verdict: reproduced
