claim: The 4-link tracks its multi-step reference (4.2.2) for 3 steps from an initial error, the convergence not significantly
  influenced by the impacts.
where: Figs. 4.11-4.12, section 4.2.2
passage: The corresponding simulations of the multi-step walking reference trajectory tracking during 3 steps with an
  initial error in angular positions and velocities are shown in Figures 4.11a, b and 4.12a, b. One can easily see that
  the convergence during three steps to reference angular positions and velocities depicted in figures with dotted line
  is not significantly influenced by the impact.
page: 45-51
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
why: 'the thesis''s design with the end slopes (4.27)-(4.28) meets alpha = 0 inside every step (docs/four-link.md); the
  nearest variant (zero-slope knees (4.3), design (4.2.1) on the embedded Acrobot) tunes and walks 150 steps with a stable
  fixed point (0.754), but settles on its own orbit: post-impact xi error 2.59 (pseudo-passive: 2.06), steps of 0.514
  s for T = 0.5 s; and a robot could not do it: the hip asks 576 N m at t = 0 of step 1 against 39 N m (3.31 kN m at
  its peak)'
figure: positions_velocities
