# The planar three-link biped with a torso of Grizzle, Abba and Plestan, "Asymptotically stable walking
# for biped robots: analysis via systems with impulse effects", IEEE TAC 46(1), 2001, with the numbers of
# the companion code of Westervelt, Grizzle, Chevallereau, Choi and Morris, "Feedback Control of Dynamic
# Bipedal Robot Locomotion" (CRC Press, 2007), model_params_three_link.m (as published, e.g., in
# zi-w/Max-value-Entropy-Search test_functions/WGCCM_three_link_walker_example/): legs of r = 1 m and
# m = 5 kg each, its mass at r/2, a hip mass M_H = 15 kg and a torso mass M_T = 10 kg at L = 0.5 m from
# the hip, every mass a point (no rotational inertia); g = 9.81 m/s^2 here (9.8 there). q3 is the torso relative to the stance leg; an upright torso over a vertical
# stance leg is q3 = 0.
# Actuator limits: RABBIT's (100 N m, 20 rad/s, configs/robots/five_link.yaml) scaled to this robot by
# dynamic similarity (Froude scaling, Alexander and Jayes, J. Zool. 201, 1983): 0.398 m g l with
# m = 35 kg and l = 1 m gives 137 N m, and 5.71 sqrt(g / l) gives 17.9 rad/s. Chosen before any walk
# was judged against them. Friction 0.6, as FROST's RABBIT contact (example/rabbit/domains/RightStance.m).
# The torso's range keeps it within 1.5 rad of the stance leg (a fall, not a gait, beyond).
kind: planar_biped
description: three-link biped with a torso (Grizzle, Abba and Plestan 2001 parameters)
source: >-
  Grizzle, Abba and Plestan, IEEE TAC 46(1) 2001; numbers of Westervelt et al. (2007) companion code
  model_params_three_link.m (r = 1 m, m = 5 kg, M_H = 15 kg, M_T = 10 kg, L = 0.5 m)
segments:
  - {name: stance_leg, parent: null, joint: pivot, length: 1.0, mass: 5.0, com: 0.5, inertia: 0.0}
  - {name: swing_leg, parent: stance_leg, joint: hip, mirror: stance_leg}
  - {name: torso, parent: stance_leg, joint: torso, length: 0.5, mass: 10.0, com: 0.5, inertia: 0.0,
     range: [-1.5, 1.5]}
point_masses: [{at: hip, mass: 15.0}]
hip: hip
swing_foot: swing_leg
gravity: 9.81
slope: 0.0
friction: 0.6
actuators:
  torque_limit: 137.0
  rate_limit: 17.9
  source: >-
    RABBIT's limits (FROST example/rabbit/model/get_bounds.m) scaled by dynamic similarity to 35 kg and 1 m
    legs: 0.398 m g l and 5.71 sqrt(g / l)
  # the hip motors sit between the torso and each leg (q2 is the angle between the legs)
  motors:
    - {name: stance_hip, between: [stance_leg, torso]}
    - {name: swing_hip, between: [torso, swing_leg]}
