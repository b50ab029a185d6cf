claim: '(7.9) as printed is equivalent to the Poincare test: at walkctl''s designed gain it says what the numeric Poincare
  map says.'
where: (7.9), section 7.2
passage: This proof of the Acrobot walking stability is equivalent to the stability proof by Poincaré sections.
page: 92-98
chapter: 7
experiment: ../chapter7_analytic_test.yaml
check: identity
identity: analytic_test
quantity: as_printed_79
judge:
  above: 1.0
thesis: '(7.9): J_xi X^-1(T) Phi(T) X(0)'
verdict: differs
why: at walkctl's designed gain (7.9) as printed reads 1.02 (unstable) for a walk whose numeric Poincare map has spectral
  radius 0.2588, so the two are not equivalent there; with the saltation term they are (ch7_analytic_test). The thesis's
  own gain is complex-pole and cannot be set in the extended design yet
