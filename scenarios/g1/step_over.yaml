# Paper Fig. 6 for Unitree G1: with the left hand on a support, the right foot steps forward over a
# sphere and back again (7 stances, 13 segments), on the planning model derived from G1's URDF
# (../robots/g1_model.yaml, `mcdcm robot ../robots/g1.yaml --derive`). Scaled by hand to its
# derived reach: feet at y = ±0.10 m, CoM at 0.66 m, a 0.25 m step over a sphere of radius
# 0.025 m with the swing 0.06 m high (the box's d spans 0.55-0.65 m), the hand on a 0.74 m table
# at its side. G1's sole reaches 12 cm ahead of the ankle and 5 cm behind it: the sphere sits
# between the two soles (1.5 cm from each), the swing rises nearly straight up first so the toe
# clears it, the hand presses the table turned 45° about the normal (at yaw 0 the wrist pitch
# is at its limit), and σ3/σ5's VRP lies 7.5 mm from the standing sole's centre line (its CoP
# box is 5 cm wide). Execute it on G1's own tree: `mcdcm run scenarios/g1/step_over.yaml --urdf-robot
# scenarios/robots/g1.yaml` (docs/urdf-robots.md). SI units (m, s). Format: docs/scenario-format.md.
name: step_over_g1
description: Step over a spherical obstacle and back, left hand on a support (paper Fig. 6), Unitree G1
robot: ../robots/g1_model.yaml
seed: 1
planner: {improve_order: longest_first}
environment:
  - {type: ground, height: 0.0}
  - {type: sphere, name: obstacle, center: [0.16, -0.10, 0.0], radius: 0.025}
  - {type: box, name: support, center: [0.15, 0.32, 0.37], size: [0.2, 0.2, 0.74]}
contacts:
  foot_r_back:  {limb: foot_r, position: [0.00, -0.10, 0.0]}
  foot_r_front: {limb: foot_r, position: [0.25, -0.10, 0.0]}
  foot_l:       {limb: foot_l, position: [0.00,  0.10, 0.0]}
  hand_l:       {limb: hand_l, position: [0.15, 0.30, 0.74], rpy_deg: [0, 0, -45]}
stances:
  - {contacts: [foot_r_back, foot_l], vrp: [0.02, 0.0, 0.66]}
  - {contacts: [foot_r_back, foot_l, hand_l], vrp: [0.02, 0.015, 0.66]}
  - {contacts: [foot_l, hand_l], vrp: [0.06, 0.0925, 0.66]}
  - {contacts: [foot_r_front, foot_l, hand_l], vrp: [0.12, 0.0, 0.66]}
  - {contacts: [foot_l, hand_l], vrp: [0.06, 0.0925, 0.66]}
  - {contacts: [foot_r_back, foot_l, hand_l], vrp: [0.02, 0.015, 0.66]}
  - {contacts: [foot_r_back, foot_l], vrp: [0.02, 0.0, 0.66]}
x0: [0.02, 0.00, 0.66]
swings:
  - {limb: foot_r, from: foot_r_back, to: foot_r_front, via: [[0.01, -0.10, 0.06], [0.23, -0.10, 0.06]]}
  - {limb: foot_r, from: foot_r_front, to: foot_r_back, via: [[0.23, -0.10, 0.06], [0.01, -0.10, 0.06]]}
