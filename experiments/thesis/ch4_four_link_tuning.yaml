claim: The 4-link's pseudo-passive reference with knee constraints (4.3) tunes and lands at T.
where: section 4.1.2, (4.3)
passage: The initial value of $\xi_2(0)$ is found numerically in a way that the swing leg finishes on the ground at the
  end of the step.
page: '38'
chapter: 4
experiment: ../four_link_pseudo_passive.yaml
check: tune
quantity: landing_error
judge:
  below: 1.0e-09
thesis: section 4.1.2, knee constraints (4.3)
verdict: reproduced with a correction
correction: '(4.3): zero end slopes; the knee profile is the quartic matching the end slopes'
