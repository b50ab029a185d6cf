claim: With the thesis's gains (K~ = -(9, 6, 12, 8), Theta = 15) the analytical design's walk on the multi-step reference
  has a stable fixed point of its Poincare map.
where: section 7.2 (analytical design), the thesis's gains
passage: To track the multi-step walking reference trajectory for Acrobot using the analytical design described in Section
  5.3, the feedback gain $\tilde{K} = -(9, 6, 12, 8)$ is used together with the “amplifying” parameter $\Theta = 15$.
  ... One can see that the Poincaré test of stability is fulfilled, therefore, Acrobot walking controlled using the analytical
  design approach is stable.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- 'controller={"kind": "analytical", "gains": [-9.0, -6.0, -12.0, -8.0], "theta": 15.0}'
quick: false
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'section 7.2, K~ = -(9, 6, 12, 8), Theta = 15: stable'
verdict: reproduced
