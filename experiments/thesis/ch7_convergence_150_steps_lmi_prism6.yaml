claim: 'The LMI design''s walk on the multi-step reference converges towards its periodic motion within about 150 steps:
  from the initial error, the distance to the fixed point on the section stays below 1 % of its start before step 150
  (Fig. 7.1).'
where: Fig. 7.1, section 7.2 (LMI design)
passage: Figures 7.1a, b show phase-plane plots of variables q_1 and q_2 . The convergence towards a periodic motion
  is clearly seen from simulations of approximately 150 steps.
page: 92-98
chapter: 7
experiment: ../acrobot_multi_step.yaml
check: poincare
overrides:
- controller=lmi_prism6
quick: false
quantity: steps_to_1_percent
judge:
  below: 150.0
thesis: 'Fig. 7.1: phase-plane plots of about 150 steps converging to the periodic motion'
verdict: reproduced
