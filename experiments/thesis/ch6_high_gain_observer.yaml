claim: 'The high-gain observer''s estimates converge to the state within the first step: the xi estimate error at T below
  5 % of its value at 0.'
where: Figs. 6.5-6.6, section 6.1.2
passage: Figure 6.6. (a) Convergence of estimates $\eta_{2,3,4}$ to real values of $\xi_{2,3,4}$ and a time response
  of errors of estimates $e_{2,3,4}$.
page: 84-88
chapter: 6
experiment: ../acrobot_high_gain_observer.yaml
check: walk
quick_steps: 3
quantity: estimate_decay
judge:
  below: 0.05
thesis: the high-gain observer's estimates converge
verdict: reproduced
