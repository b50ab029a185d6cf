claim: The lmi prism design with the thesis's gains (K = 1e4 (-1.9087, -1.2097, -0.1781, -0.0090)) tracks the pseudo-passive
  reference for one step within +-10 N m (Fig. 5.5b).
where: Figs. 5.4-5.5, section 5.2, the thesis's gains
passage: Convergence is very good now and the saturation limit in the range ± 10 Nm now ensures a realistic imple-
page: 56-60
chapter: 5
experiment: ../chapter5_lmi_prism.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  equals: falls in step 2 (singular)
thesis: K = 1e4 (-1.9087, -1.2097, -0.1781, -0.0090), +-10 N m
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such; with the thesis''s gains on
  walkctl''s robot, clipped at +-10 N m, the walk falls in step 2 (the singular set); step 1 lands 0.17 s late with an
  RMS error of 0.29 rad. With walkctl''s designed gains: ch5_lmi_prism_saturated'
overrides:
- 'controller={"kind": "lmi", "polytope": "prism6", "gain": [-19087.0, -12097.0, -1781.0, -90.0]}'
quick: false
