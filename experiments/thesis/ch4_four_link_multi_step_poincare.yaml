claim: 'walkctl''s own: the 4-link''s multi-step walk (the nearest faithful variant) has a stable fixed point of its
  Poincare map.'
where: sections 4.2.2, 7.1 (no 4-link Poincare analysis)
passage: 'no passage: project claim'
chapter: 4
experiment: ../four_link_multi_step.yaml
check: poincare
quick: false
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: section 4.2.2 (the thesis gives no Poincare analysis of the 4-link)
verdict: extension
why: the thesis has no 4-link Poincare analysis; ours is on the 8-D section t = T/2
