claim: 'The multi-step reference repeats through the impact: its state at T maps onto its state at 0.'
where: (4.14), section 4.2.1
passage: i.e. after the impact at the end of the step the configuration and the angular velocities after relabeling are
  the same as at the beginning of that step and thereby the next step can repeat exactly the previous one.
page: 40-45
chapter: 4
experiment: ../acrobot_multi_step.yaml
check: identity
identity: cyclic_reference
quantity: impact_map_error
judge:
  below: 1.0e-08
thesis: 'section 4.2.1: w_ref = a + b t from (4.14), cyclic through the impact map'
verdict: reproduced with a correction
correction: '(4.14): T/2 where T/6 is printed'
