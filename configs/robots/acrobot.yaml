# The Acrobot walker of section 2.1.1: two identical straight legs joined at the hip (2.8), (2.19).
# Project defaults (the thesis gives no numbers): uniform legs of 5 kg and 1 m, centre of mass
# at 0.5 m, inertia m l^2/12. The hip point mass is 0 here; compass_gait sets it.
# Actuator limits: RABBIT's (100 N m, 20 rad/s, configs/robots/five_link.yaml) scaled to this robot by
# dynamic similarity (Froude scaling, Alexander and Jayes, J. Zool. 201, 1983): torque in units of
# m g l (RABBIT: 100 / (32 kg x 9.81 x 0.8 m) = 0.398) and rates in units of sqrt(g / l) (RABBIT:
# 20 x sqrt(0.8 / 9.81) = 5.71), with this robot's total mass m and leg length l. Chosen before any walk was
# judged against them. Friction 0.6, as FROST's RABBIT contact (example/rabbit/domains/RightStance.m).
kind: planar_biped
description: Acrobot of section 2.1.1, two identical uniform legs
source: project default (the thesis gives no numeric parameters)
segments:
  - {name: stance_leg, parent: null, joint: pivot, length: 1.0, mass: 5.0, com: 0.5, inertia: null}
  - {name: swing_leg, parent: stance_leg, joint: hip, mirror: stance_leg}
point_masses: [{at: hip, mass: 0.0}]
hip: hip
swing_foot: swing_leg
gravity: 9.81
slope: 0.0
friction: 0.6
actuators:
  torque_limit: 39.0
  rate_limit: 17.9
  source: >-
    RABBIT's limits (FROST example/rabbit/model/get_bounds.m) scaled by dynamic similarity to 10 kg and 1 m
    legs: 0.398 m g l and 5.71 sqrt(g / l)
