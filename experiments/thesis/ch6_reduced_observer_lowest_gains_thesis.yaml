claim: 'The reduced observer''s lowest gains k2 = 1, k4 = 2 can be used with 2 % initial estimate error: the walk on
  the estimates goes on (walkctl''s multi-step walk, analytical Theta = 5, clipped at 20 N m).'
where: section 6.1.1, the thesis's lowest gains
passage: It was shown in [4] that the lowest possible gains of the observer $k_2 = 1$ and $k_4 = 2$ could be used with
  initial observer errors approximately 2% of real values ξ_2, ξ_4 .
page: 81-84
chapter: 6
experiment: ../acrobot_reduced_observer.yaml
check: walk
overrides:
- observer.k2=1
- observer.k4=2
- observer.initial_error=0.02
quick: false
quantity: outcome
judge:
  equals: walks
thesis: k2 = 1, k4 = 2 at 2 % (shown in [4], not in the thesis)
verdict: reproduced
