# RABBIT, the planar five-link biped (torso, two femurs, two tibias) of Chevallereau et al. (2003),
# with the parameters of Westervelt, Grizzle, Chevallereau, Choi and Morris, "Feedback Control of
# Dynamic Bipedal Robot Locomotion" (CRC Press, 2007), as published in the FROST model
#   ayonga/frost-dev, example/rabbit/urdf/five_link_walker.xacro (commit 5a49a95, 2017-06-05):
#   torso 12 kg, 0.63 m, centre of mass 0.24 m above the hip, 1.33 kg m^2 about it;
#   femur 6.8 kg, 0.4 m, 0.11 m below the hip, 0.47 kg m^2;
#   tibia 3.2 kg, 0.4 m, 0.24 m below the knee (0.16 m above the foot), 0.2 kg m^2.
# Every centre of mass is measured from the joint nearer the hip, inertias about the centre of mass.
# The other public set (Westervelt, Grizzle and Koditschek 2003, as coded in the OptimTraj demo
# MatthewPeterKelly/OptimTraj demo/fiveLinkBiped/costOfTransport/getPhysicalParameters.m) has a
# 20 kg torso of 2.22 kg m^2, femurs of 1.08 and tibias of 0.93 kg m^2, and centre-of-mass numbers
# 0.2 / 0.163 / 0.128 m whose reference point is inconsistent there (the torso's is measured from its
# top); the 2001 script it derives from gives them as first moments (kg m) about the joints. The
# rotor inertia of RABBIT's 50:1 gearboxes (0.000332 kg m^2) is not included, as in SimRabbit.
# Here this table sits in walkctl's convention: a segment's centre of mass from its proximal joint
# along the chain from the stance foot, so the stance tibia's is 0.4 - 0.24 = 0.16 m from the foot
# and the stance femur's 0.4 - 0.11 = 0.29 m from the knee. q5 is the torso relative to the stance
# femur; an upright torso over a straight stance leg is q5 = 0.
kind: planar_biped
description: RABBIT five-link biped with a torso (Westervelt et al. 2007 parameters)
source: >-
  Westervelt et al., Feedback Control of Dynamic Bipedal Robot Locomotion (2007), via ayonga/frost-dev
  example/rabbit/urdf/five_link_walker.xacro (commit 5a49a95)
segments:
  - {name: stance_tibia, parent: null, joint: pivot, length: 0.4, mass: 3.2, com: 0.16, inertia: 0.2}
  - {name: stance_femur, parent: stance_tibia, joint: stance_knee, length: 0.4, mass: 6.8, com: 0.29,
     inertia: 0.47, range: [-2.5, 0.05]}
  - {name: swing_femur, parent: stance_femur, joint: hip, mirror: stance_femur}
  - {name: swing_tibia, parent: swing_femur, joint: swing_knee, mirror: stance_tibia, range: [-0.05, 2.5]}
  - {name: torso, parent: stance_femur, joint: torso, length: 0.63, mass: 12.0, com: 0.24, inertia: 1.33,
     range: [-1.5, 1.5]}
hip: hip
swing_foot: swing_tibia
gravity: 9.81
slope: 0.0
# RABBIT's actuator bounds and foot friction as in FROST's gait optimization of this robot
# (example/rabbit/model/get_bounds.m: torque -100..100 N m on the four actuated joints, joint rates
# -20..20 rad/s; example/rabbit/domains/RightStance.m: mu = 0.6), commit 1494a24.
friction: 0.6
# RABBIT's motors are its two knees and two hips, each hip between the torso and a femur; here q2 (hip) is
# the swing femur relative to the stance femur and q5 (torso) the torso relative to the stance femur, so the
# stance hip motor turns q5 and the swing hip motor q2 - q5 (the limits hold for the motors).
actuators:
  torque_limit: 100.0
  rate_limit: 20.0
  source: ayonga/frost-dev example/rabbit/model/get_bounds.m (commit 1494a24)
  motors:
    - {name: stance_knee, between: [stance_tibia, stance_femur]}
    - {name: swing_knee, between: [swing_femur, swing_tibia]}
    - {name: stance_hip, between: [stance_femur, torso]}
    - {name: swing_hip, between: [torso, swing_femur]}
