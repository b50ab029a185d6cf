kind: clip
tau_max: 20.0   # N m
