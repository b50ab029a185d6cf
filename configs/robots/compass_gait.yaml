# Compass gait: the default legs plus a 10 kg point mass at the hip (a = b = 0.5 m).
kind: acrobot
leg_mass: 5.0
leg_length: 1.0
leg_com: 0.5
leg_inertia: null
hip_mass: 10.0
gravity: 9.81
slope: 0.0
