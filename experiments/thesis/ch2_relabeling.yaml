claim: 'The relabeling after the impact swaps the legs: the new stance foot is the old swing foot.'
where: (2.37)-(2.38), section 2.2
passage: During the impact, it is assumed that the swing leg and the stance leg becomes the new stance leg and the new
  swing leg, respectively, and Acrobot coordinates q_1 and q_2 are relabeled.
page: 17-21
chapter: 2
experiment: ../acrobot_multi_step.yaml
check: identity
identity: relabeling
quantity: feet_swap_error
judge:
  below: 1.0e-12
thesis: '(2.37)-(2.38): q1~ = pi - q1 - q2, q1~'' = -q1'' - q2'''
verdict: reproduced with a correction
correction: '(2.37)-(2.38): q1~ = q1 + q2 - pi, q2~ = 2 pi - q2'
