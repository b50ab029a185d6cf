# Compass gait: the default Acrobot legs plus a 10 kg point mass at the hip (a = b = 0.5 m).
# Actuator limits: RABBIT's (100 N m, 20 rad/s, configs/robots/five_link.yaml) scaled to this robot by
# dynamic similarity (Froude scaling, Alexander and Jayes, J. Zool. 201, 1983): torque in units of
# m g l (RABBIT: 100 / (32 kg x 9.81 x 0.8 m) = 0.398) and rates in units of sqrt(g / l) (RABBIT:
# 20 x sqrt(0.8 / 9.81) = 5.71), with this robot's total mass m and leg length l. Chosen before any walk was
# judged against them. Friction 0.6, as FROST's RABBIT contact (example/rabbit/domains/RightStance.m).
kind: planar_biped
description: compass gait, the Acrobot with a hip mass
source: project default (the thesis gives no numeric parameters); the hip mass as in Drake's CompassGait
segments:
  - {name: stance_leg, parent: null, joint: pivot, length: 1.0, mass: 5.0, com: 0.5, inertia: null}
  - {name: swing_leg, parent: stance_leg, joint: hip, mirror: stance_leg}
point_masses: [{at: hip, mass: 10.0}]
hip: hip
swing_foot: swing_leg
gravity: 9.81
slope: 0.0
friction: 0.6
actuators:
  torque_limit: 78.0
  rate_limit: 17.9
  source: >-
    RABBIT's limits (FROST example/rabbit/model/get_bounds.m) scaled by dynamic similarity to 20 kg and 1 m
    legs: 0.398 m g l and 5.71 sqrt(g / l)
