claim: 'The box (LMI over the rectangular set) needs more torque than every other design of sections 5.2-5.6: its 25
  N m ''could not be further lowered'', while the others are shown at 10 or 15 N m.'
where: sections 5.2-5.6
passage: Experimentally, the saturation limit could not be further lowered without losing the stable tracking. ... Summarizing,
  using the rectangular box to estimate the values of $\mu(t)$ produces highly conservative and practically unacceptable
  design.
page: 56-76
chapter: 5
experiment: ../chapter5_analytical.yaml
check: saturation_study
quick: false
quantity: box_needs_most_pseudo_passive
judge:
  equals: 'no: tilde_analytical need more'
thesis: box 25 N m, a minimum ('could not be further lowered'); prism, analytical, approximate shown at 10 N m and extended,
  tilde at 15 N m, the limits of their demonstrations, not minima
verdict: differs
why: 'on the thesis''s pseudo-passive reference the box is not the most demanding: tilde needs more (38 N m), and the
  box and the extended design are tied within the bisection''s 0.25 N m; the limits are the study''s criterion (20 steps
  and a stable fixed point), in N m on a robot the thesis does not give, so only the ordering is judged'
