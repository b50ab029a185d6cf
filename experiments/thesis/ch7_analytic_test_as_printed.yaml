claim: (7.9) as printed (without the moving impact time) gives the stability of the walk.
where: (7.9)
chapter: 7
experiment: ../chapter7_analytic_test.yaml
check: identity
identity: analytic_test
quantity: as_printed_79
judge:
  above: 1.0
thesis: '(7.9): J_xi X^-1(T) Phi(T) X(0)'
verdict: differs
why: as printed it reads 1.02 (unstable) for a walk whose numeric Poincare map has spectral radius 0.2588; the saltation
  term restores 0.2588 (ch7_analytic_test)
