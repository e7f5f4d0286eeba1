# Paper Fig. 6 for PAL Talos: with the left hand on a support, the right foot steps forward over a
# sphere and back again (7 stances, 13 segments), on the planning model derived from Talos's URDF
# (../robots/talos_model.yaml, `mcdcm robot ../robots/talos.yaml --derive`). Scaled by hand to its
# derived reach: feet at y = ±0.086 m (its hips), CoM at 0.82 m, a 0.41 m step over a sphere of
# radius 0.09 m with the swing 0.14 m high, the hand on a 0.85 m table at its side; the front
# contact is far enough that its 21 cm sole clears the sphere, and the swing rises almost
# straight up and lands from 6 cm ahead of the sphere (rising diagonally, the toe struck it). Execute it on Talos's own tree:
# `mcdcm run scenarios/talos/step_over.yaml --urdf-robot scenarios/robots/talos.yaml`
# (docs/urdf-robots.md). SI units (m, s). Format: docs/scenario-format.md.
name: step_over_talos
description: Step over a spherical obstacle and back, left hand on a support (paper Fig. 6), PAL Talos
robot: ../robots/talos_model.yaml
seed: 1
planner: {improve_order: longest_first}
environment:
  - {type: ground, height: 0.0}
  - {type: sphere, name: obstacle, center: [0.20, -0.086, 0.0], radius: 0.09}
  - {type: box, name: support, center: [0.32, 0.45, 0.425], size: [0.30, 0.30, 0.85]}
contacts:
  foot_r_back:  {limb: foot_r, position: [0.00, -0.086, 0.0]}
  foot_r_front: {limb: foot_r, position: [0.41, -0.086, 0.0]}
  foot_l:       {limb: foot_l, position: [0.00,  0.086, 0.0]}
  hand_l:       {limb: hand_l, position: [0.32,  0.36, 0.85]}
stances:
  - {contacts: [foot_r_back, foot_l], vrp: [0.0, 0.00, 0.82]}
  - {contacts: [foot_r_back, foot_l, hand_l], vrp: [0.0, 0.02, 0.82]}
  - {contacts: [foot_l, hand_l], vrp: [0.10, 0.08, 0.82]}
  - {contacts: [foot_r_front, foot_l, hand_l], vrp: [0.11, 0.00, 0.82]}
  - {contacts: [foot_l, hand_l], vrp: [0.10, 0.08, 0.82]}
  - {contacts: [foot_r_back, foot_l, hand_l], vrp: [0.0, 0.02, 0.82]}
  - {contacts: [foot_r_back, foot_l], vrp: [0.0, 0.00, 0.82]}
x0: [0.0, 0.00, 0.82]
swings:
  - {limb: foot_r, from: foot_r_back, to: foot_r_front, via: [[0.02, -0.086, 0.14], [0.35, -0.086, 0.14]]}
  - {limb: foot_r, from: foot_r_front, to: foot_r_back, via: [[0.35, -0.086, 0.14], [0.02, -0.086, 0.14]]}
