# Reduced observer of section 6.1.1 with the thesis gains; ideal sensors.
kind: reduced
k2: 10.0
k4: 10.0
initial_error: 0.5
