claim: The lmi prism design on the multi-step reference has a stable fixed point of the Poincare map (section 7.2's table).
where: section 7.2 (LMI design)
passage: To track the multi-step walking reference trajectory by Acrobot using the LMI design described in Section 5.2,
  the feedback gain $K = -10^5 \cdot [5.2958, 2.9152, 0.4415, 0.0145]$ is used. ... therefore, Acrobot walking controlled
  by the LMI method is stable according to the Poincaré test of stability.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=lmi_prism
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'LMI: stable'
verdict: reproduced
