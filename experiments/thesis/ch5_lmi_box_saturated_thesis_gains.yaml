claim: The lmi box design with the thesis's gains (K = 1e5 (-3.5810, -1.8147, -0.1854, -0.0037)) tracks the pseudo-passive
  reference for one step within +-25 N m (Fig. 5.3b).
where: Figs. 5.2-5.3, section 5.2, the thesis's gains
passage: The initial torque as a result of quite large gain is unrealistic for the “real” model of Acrobot, so, a saturation
  limit in the range ± 25 Nm is used, see Figure 5.3a. ... Experimentally, the saturation limit could not be further
  lowered without losing the stable tracking.
page: 56-60
chapter: 5
experiment: ../chapter5_lmi_box.yaml
check: walk
quick_steps: 3
quantity: outcome
judge:
  equals: falls in step 3 (singular)
thesis: K = 1e5 (-3.5810, -1.8147, -0.1854, -0.0037), +-25 N m
verdict: not comparable
why: 'the thesis gives no robot parameters, so a limit in N m is not comparable as such; with the thesis''s gains on
  walkctl''s robot, clipped at +-25 N m, the walk falls in step 3 (the singular set); step 1 lands 0.12 s late, its stance
  foot at the friction limit (0.6016 against 0.6) at 0.574 s. With walkctl''s designed gains: ch5_lmi_box_saturated'
overrides:
- 'controller={"kind": "lmi", "polytope": "box", "gain": [-358100.0, -181470.0, -18540.0, -370.0]}'
quick: false
