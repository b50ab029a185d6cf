claim: With the thesis's gains (K = -1e5 (5.2958, 2.9152, 0.4415, 0.0145), the gain section 7.2 prints for the LMI design)
  the LMI design's walk on the multi-step reference has a stable fixed point of its Poincare map.
where: section 7.2 (LMI design), the thesis's gains
passage: To track the multi-step walking reference trajectory by Acrobot using the LMI design described in Section 5.2,
  the feedback gain $K = -10^5 \cdot [5.2958, 2.9152, 0.4415, 0.0145]$ is used. ... therefore, Acrobot walking controlled
  by the LMI method is stable according to the Poincaré test of stability.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- 'controller={"kind": "lmi", "polytope": "box", "gain": [-529580.0, -291520.0, -44150.0, -1450.0]}'
quick: false
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'section 7.2, K = -1e5 (5.2958, 2.9152, 0.4415, 0.0145), the gain section 7.2 prints for the LMI design: stable'
verdict: reproduced
