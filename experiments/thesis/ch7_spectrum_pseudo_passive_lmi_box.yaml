claim: 'walkctl''s own: the lmi box design on the pseudo-passive reference has a stable fixed point of its Poincare map
  (section t = T/2 of section 7.1).'
where: section 7.2 (no pseudo-passive analysis)
passage: 'no passage: project claim'
chapter: 7
experiment: ../acrobot_pseudo_passive.yaml
check: poincare
quick: false
overrides:
- controller=lmi_box
- saturation=none
quick_steps: 10
quantity: spectral_radius
judge:
  below: 1.0
thesis: 'none: section 7.2 analyses the multi-step reference only (every subsection starts ''To track the multi-step
  walking reference trajectory''); ''pseudo-passive'' does not occur in it'
verdict: extension
why: 'no passage of the thesis: a stability result of walkctl''s own, beside section 7.2''s multi-step rows (ch7_spectrum_multi_step_*)'
