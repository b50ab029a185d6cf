# The 4-link of section 2.1.2: two legs of a shank and a thigh, knees actuated.
# Project defaults: thigh and shank uniform rods of 2.5 kg and 0.5 m, so that a leg with its knee
# locked straight is the default Acrobot leg. Joint order of (2.26): q1 pivot, q2 hip, q3 stance
# knee, q4 swing knee. Knee ranges forbid hyperextension (stance knee bends to negative angles,
# swing knee to positive ones, with this table's sign convention).
# Actuator limits: RABBIT's (100 N m, 20 rad/s, configs/robots/five_link.yaml) scaled to this robot by
# dynamic similarity (Froude scaling, Alexander and Jayes, J. Zool. 201, 1983): torque in units of
# m g l (RABBIT: 100 / (32 kg x 9.81 x 0.8 m) = 0.398) and rates in units of sqrt(g / l) (RABBIT:
# 20 x sqrt(0.8 / 9.81) = 5.71), with this robot's total mass m and leg length l. Chosen before any walk was
# judged against them. Friction 0.6, as FROST's RABBIT contact (example/rabbit/domains/RightStance.m).
kind: planar_biped
description: 4-link biped of section 2.1.2, uniform thighs and shanks
source: project default (the thesis gives no numeric parameters)
segments:
  - {name: stance_shank, parent: null, joint: pivot, length: 0.5, mass: 2.5, com: 0.25, inertia: null}
  - {name: stance_thigh, parent: stance_shank, joint: stance_knee, length: 0.5, mass: 2.5, com: 0.25,
     inertia: null, range: [-2.5, 0.05]}
  - {name: swing_thigh, parent: stance_thigh, joint: hip, mirror: stance_thigh}
  - {name: swing_shank, parent: swing_thigh, joint: swing_knee, mirror: stance_shank, range: [-0.05, 2.5]}
point_masses: [{at: hip, mass: 0.0}]
hip: hip
swing_foot: swing_shank
gravity: 9.81
slope: 0.0
friction: 0.6
actuators:
  torque_limit: 39.0
  rate_limit: 17.9
  source: >-
    RABBIT's limits (FROST example/rabbit/model/get_bounds.m) scaled by dynamic similarity to 10 kg and 1 m
    legs: 0.398 m g l and 5.71 sqrt(g / l)
