claim: The analytic test of the extended design's hybrid error dynamics says the walk is stable.
where: (7.5)-(7.10), section 7.2
passage: This proof of the Acrobot walking stability is equivalent to the stability proof by Poincaré sections. The Poincaré
  test gives eigenvalues, indeed, inside the unit circle.
page: 92-98
chapter: 7
experiment: ../chapter7_analytic_test.yaml
check: identity
identity: analytic_test
quantity: with_saltation
judge:
  below: 1.0
thesis: '(7.9)-(7.10): spectral radius of the monodromy through the impact'
verdict: reproduced with a correction
correction: '(7.5)-(7.9): the saltation projection of the moving impact time'
