claim: The analytical design with the thesis's gains (K~ = -(9, 6, 12, 8), Theta = 20) tracks the pseudo-passive reference
  for one step within +-10 N m (Fig. 5.8b).
where: Figs. 5.7-5.8, section 5.3, the thesis's gains
passage: To track the above pseudo-passive reference trajectory, Theorem 5.3.1 is used with gains $\tilde{K} = -(9, 6,
  12, 8)$ and with the “amplifying” parameter $\Theta = 20$. ... Finally, an animation of corresponding Acrobot walking
  with torque saturation in the range $\pm 10\text{Nm}$ is shown in Figure 5.8b.
page: 60-62
chapter: 5
experiment: ../chapter5_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  equals: falls in step 2 (singular)
thesis: K~ = -(9, 6, 12, 8), Theta = 20, +-10 N m
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such; with the thesis''s gains on
  walkctl''s robot, clipped at +-10 N m, the walk falls in step 2 (the singular set); step 1 lands 0.35 s late with an
  RMS error of 1.14 rad, and its impact already breaks lift-off. With walkctl''s designed gains: ch5_analytical_saturated'
overrides:
- 'controller={"kind": "analytical", "gains": [-9.0, -6.0, -12.0, -8.0], "theta": 20.0}'
quick: false
