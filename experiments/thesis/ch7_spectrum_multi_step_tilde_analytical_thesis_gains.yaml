claim: With the thesis's gains (K = (-16, -32, -24, -8), Theta = 15) the yet another analytical design's walk on the
  multi-step reference has a stable fixed point of its Poincare map.
where: section 7.2 (yet another analytical design), the thesis's gains
passage: To track the multi-step walking reference trajectory by Acrobot using the yet another analytical design described
  in Section 5.6, the feedback gain $K = [-16, -32, -24, -8]$ ... One can see that the Poincaré test of stability is
  fulfilled, therefore, Acrobot walking controlled using the yet another analytical design approach is stable.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- 'controller={"kind": "tilde_analytical", "gains": [-16.0, -32.0, -24.0, -8.0], "theta": 15.0}'
quick: false
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'section 7.2, K = (-16, -32, -24, -8), Theta = 15: stable'
verdict: reproduced
