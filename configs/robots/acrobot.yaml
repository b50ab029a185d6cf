# Default Acrobot: two identical uniform legs (project assumption; the thesis gives no numbers).
kind: acrobot
leg_mass: 5.0        # kg
leg_length: 1.0      # m
leg_com: 0.5         # m from the foot
leg_inertia: null    # null = uniform rod, m l^2 / 12
hip_mass: 0.0        # kg
gravity: 9.81        # m/s^2
slope: 0.0           # rad
