claim: The tilde analytical design with the thesis's gains (K = (-16, -32, -24, -8), Theta = 10) tracks the pseudo-passive
  reference for one step within +-15 N m (Fig. 5.15b).
where: Figs. 5.14-5.15, section 5.6, the thesis's gains
passage: Finally, the animation of corresponding Acrobot walking with torque saturation in the range $\pm 15\text{Nm}$
  is shown in Figure 5.15b.
page: 73-76
chapter: 5
experiment: ../chapter5_tilde_analytical.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  equals: falls in step 2 (fell)
thesis: K = (-16, -32, -24, -8), Theta = 10, +-15 N m
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such; with the thesis''s gains on
  walkctl''s robot, clipped at +-15 N m, the walk falls in step 2 (hold; in step 1 with continue); step 1 lands 0.47
  s late with an RMS error of 1.98 rad. With walkctl''s designed gains: ch5_tilde_analytical_saturated'
overrides:
- 'controller={"kind": "tilde_analytical", "gains": [-16.0, -32.0, -24.0, -8.0], "theta": 10.0}'
quick: false
