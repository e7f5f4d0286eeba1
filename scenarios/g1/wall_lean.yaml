# Paper Fig. 5 for Unitree G1: lean on a wall with both hands and return, on the planning model
# derived from its URDF (../robots/g1_model.yaml). Scaled by hand to its derived reach: feet at
# y = ±0.10 m, CoM at 0.66 m, the wall's face 0.33 m ahead with the hands at ±0.20 m, 0.95 m
# high; in the lean the CoM is 1 cm past the toes. The durations are the paper's, fixed.
# Execute it on G1's own tree: `mcdcm run scenarios/g1/wall_lean.yaml --urdf-robot
# scenarios/robots/g1.yaml` (docs/urdf-robots.md). SI units (m, s).
name: wall_lean_g1
description: Lean on a wall with both hands and return (paper Fig. 5), Unitree G1
robot: ../robots/g1_model.yaml
seed: 1
environment:
  - {type: ground, height: 0.0}
  - {type: box, name: wall, center: [0.43, 0.0, 0.75], size: [0.20, 3.0, 1.5]}
contacts:
  foot_r: {limb: foot_r, position: [0.0, -0.10, 0.0]}
  foot_l: {limb: foot_l, position: [0.0,  0.10, 0.0]}
  hand_r: {limb: hand_r, position: [0.33, -0.20, 0.95], rpy_deg: [0, -90, 0]}
  hand_l: {limb: hand_l, position: [0.33,  0.20, 0.95], rpy_deg: [0, -90, 0]}
stances:
  - {contacts: [foot_r, foot_l],                 vrp: [0.02, 0.0, 0.66]}
  - {contacts: [foot_r, foot_l, hand_r, hand_l], vrp: [0.13, 0.0, 0.66]}
  - {contacts: [foot_r, foot_l],                 vrp: [0.02, 0.0, 0.66]}
x0: [0.02, 0.0, 0.66]
durations: [1.0, 1.5, 2.0, 1.5, 1.0]
