claim: The designs ranked by the lowest torque limit with which they still walk.
where: sections 5.2-5.6
chapter: 5
experiment: ../chapter5_analytical.yaml
check: saturation_study
quick: false
quantity: ordering_pseudo_passive
judge:
  equals: lmi_prism6 < lmi_hull < analytical < approximate_analytical < lmi_box < extended_analytical < tilde_analytical
thesis: prism = analytical = approximate (10 N m) < extended = tilde (15) < box (25)
verdict: differs
why: 'prism (8.1 N m) < analytical 10.2 < approximate 10.5 < box 10.7 ~ extended 10.7 < tilde 38: the prism, analytical
  and approximate group holds, the box is above them by 0.4 N m, not 15, and tilde is the outlier (docs/observers.md)'
