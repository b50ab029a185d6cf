claim: The 4-link walks on a cyclic multi-step reference (4.2.2).
where: section 4.2.2
chapter: 4
experiment: ../four_link_multi_step.yaml
check: walk
steps: 150
quick_steps: 3
quantity: outcome
judge:
  expect: true
thesis: 'section 4.2.2: multi-step design for the 4-link with the knee end slopes (4.27)-(4.28)'
verdict: differs
why: 'the thesis''s design with the end slopes (4.27)-(4.28) meets alpha = 0 inside every step (docs/four-link.md);
  the nearest variant (zero-slope knees (4.3), design (4.2.1) on the embedded Acrobot) tunes and walks 150 steps
  with a stable fixed point (0.754), but settles on its own orbit: post-impact xi error 2.59 (pseudo-passive: 2.06),
  steps of 0.514 s for T = 0.5 s'
figure: positions_velocities
