# Theorem 5.3.1.  K~ is the example of section 5.3; Theta = 10 is chosen for our robot
# (Theta = 20 of the thesis makes the post-impact transients of our gait reach the singular set).
kind: analytical
gains: [-9.0, -6.0, -12.0, -8.0]
theta: 10.0
