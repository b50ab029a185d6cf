# The hzd controller (walkctl.controllers.hzd): input-output linearization of an HZD gait's outputs
# y = H0 q - h_d(s) with the PD d2y/dt2 = -kp y/eps^2 - kd dy/dt/eps (Westervelt et al. 2007; epsilon = 0.1 s
# as their RABBIT examples). It tracks gaits of kind hzd only (configs/gaits/).
kind: hzd
epsilon: 0.1     # s
kp: 1.0
kd: 2.0
