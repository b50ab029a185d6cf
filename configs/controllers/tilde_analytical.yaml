kind: tilde_analytical
rate_factor: 3.0
min_rate: 8.0
