# High-gain observer of section 6.1.2, Theta = 20; L~ placed at (-1, -1.5, -2, -2.5); ideal sensors.
kind: high_gain
theta: 20.0
initial_error: 0.2
