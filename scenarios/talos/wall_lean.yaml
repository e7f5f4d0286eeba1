# Paper Fig. 5 for PAL Talos: lean on a wall with both hands and return, on the planning model
# derived from its URDF (../robots/talos_model.yaml). Scaled by hand to its derived reach: feet at
# y = ±0.086 m, CoM at 0.82 m, the wall's face 0.56 m ahead with the hands at ±0.36 m, 1.15 m
# high (its hand boxes reach sideways from the shoulders by 15-30°); in the lean the CoM is
# 1.5 cm past the toes (TORO's: 5 cm; further, the feet leave their box behind the hips). The
# durations are the paper's, fixed. Execute it on Talos's own tree: `mcdcm run
# scenarios/talos/wall_lean.yaml --urdf-robot scenarios/robots/talos.yaml` (docs/urdf-robots.md).
# SI units (m, s).
name: wall_lean_talos
description: Lean on a wall with both hands and return (paper Fig. 5), PAL Talos
robot: ../robots/talos_model.yaml
seed: 1
environment:
  - {type: ground, height: 0.0}
  - {type: box, name: wall, center: [0.66, 0.0, 1.0], size: [0.20, 3.0, 2.0]}
contacts:
  foot_r: {limb: foot_r, position: [0.0, -0.086, 0.0]}
  foot_l: {limb: foot_l, position: [0.0,  0.086, 0.0]}
  hand_r: {limb: hand_r, position: [0.56, -0.36, 1.15], rpy_deg: [0, -90, 0]}
  hand_l: {limb: hand_l, position: [0.56,  0.36, 1.15], rpy_deg: [0, -90, 0]}
stances:
  - {contacts: [foot_r, foot_l],                 vrp: [0.0, 0.0, 0.82]}
  - {contacts: [foot_r, foot_l, hand_r, hand_l], vrp: [0.12, 0.0, 0.82]}
  - {contacts: [foot_r, foot_l],                 vrp: [0.0, 0.0, 0.82]}
x0: [0.0, 0.0, 0.82]
durations: [1.0, 1.5, 2.0, 1.5, 1.0]
