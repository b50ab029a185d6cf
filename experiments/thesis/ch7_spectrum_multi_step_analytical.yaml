claim: The analytical design on the multi-step reference has a stable fixed point of the Poincare map (section 7.2's
  table).
where: section 7.2 (analytical design)
passage: To track the multi-step walking reference trajectory for Acrobot using the analytical design described in Section
  5.3, the feedback gain $\tilde{K} = -(9, 6, 12, 8)$ is used together with the “amplifying” parameter $\Theta = 15$.
  ... One can see that the Poincaré test of stability is fulfilled, therefore, Acrobot walking controlled using the analytical
  design approach is stable.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=analytical
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'analytical, K~ = -(9, 6, 12, 8), Theta = 15: eig = [0.6456, 0.5514, 0.0153, -0.0021]'
verdict: reproduced
