claim: 'With the thesis''s K~ = -(9, 6, 12, 8) and Theta = 20 on the pseudo-passive reference (Figs. 5.7-5.8), Theorem
  5.3.1 applies: its condition (5.20), M^1 - M_2 K~1/K~2 < 0, holds.'
where: (5.20), Figs. 5.7-5.8, section 5.3, the thesis's gains
passage: To track the above pseudo-passive reference trajectory, Theorem 5.3.1 is used with gains $\tilde{K} = -(9, 6,
  12, 8)$ and with the “amplifying” parameter $\Theta = 20$.
page: 60-62
chapter: 5
experiment: ../acrobot_pseudo_passive.yaml
check: identity
identity: theorem_531
overrides:
- 'controller={"kind": "analytical", "gains": [-9.0, -6.0, -12.0, -8.0], "theta": 20.0}'
quantity: holds_520
judge:
  equals: 0.0
thesis: Theorem 5.3.1 used with K~ = -(9, 6, 12, 8), Theta = 20
verdict: differs
why: 'with the thesis''s gains (5.20) fails on the pseudo-passive reference: M^1 - M_2 K~1/K~2 = +0.735 > 0 (M_2 = 0.291),
  so the thesis''s Figs. 5.7-5.8 (and the Figs. 4.7-4.8 comparison, which uses the same law) run outside Theorem 5.3.1;
  walkctl''s designed K~1 satisfies it (chapter5_analytical)'
