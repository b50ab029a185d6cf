# Theorem 5.3.1 with gains designed from the reference: K~2..K~4 from the normalized poles,
# K~1 so that (5.20) holds with a 1.5 margin.  Theta = 10 is chosen for our robot.
kind: analytical
gains: null
theta: 10.0
normalized_poles: [-1.0, -2.0, -3.0]
k1_margin: 1.5
