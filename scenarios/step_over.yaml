# Paper Fig. 6: with the left hand on a support, the right foot steps forward over a sphere of
# radius 15 cm (a step 55 cm long, swing 20 cm high) and back again: 7 stances, 13 segments.
# SI units (m, s); angles in degrees only in keys ending in _deg. Format: docs/scenario-format.md.
name: step_over
description: Step over a spherical obstacle and back, left hand on a support (paper Fig. 6)
robot: robots/toro.yaml
seed: 1
# Algorithm 2 visits the longest segments first (the paper visits j = 1..M, which here leaves
# the swing slack in a transition segment: 18.8 s instead of 7.4 s with this seed).
planner: {improve_order: longest_first}

environment:
  - {type: ground, height: 0.0}
  # The sphere's centre lies on the ground plane, so it stands 15 cm high: the paper's 20 cm
  # swing clears it by 5 cm.
  - {type: sphere, name: obstacle, center: [0.30, -0.113, 0.0], radius: 0.15}
  # A table at the robot's left; the left hand rests on its top (z = 0.85 m).
  - {type: box, name: support, center: [0.25, 0.55, 0.425], size: [0.30, 0.30, 0.85]}

contacts:
  foot_r_back:  {limb: foot_r, position: [0.00, -0.113, 0.0]}
  foot_r_front: {limb: foot_r, position: [0.55, -0.113, 0.0]}
  foot_l:       {limb: foot_l, position: [0.00,  0.113, 0.0]}
  hand_l:       {limb: hand_l, position: [0.25,  0.45, 0.85]}

# One VRP per stance: the CoM rest position of that stance (gravity compensation is feasible).
stances:
  - {contacts: [foot_r_back, foot_l],                vrp: [0.03, 0.00, 0.90]}  # σ1 stand
  - {contacts: [foot_r_back, foot_l, hand_l],        vrp: [0.03, 0.02, 0.90]}  # σ2 hand on support
  - {contacts: [foot_l, hand_l],                     vrp: [0.04, 0.10, 0.90]}  # σ3 right foot swings forward
  - {contacts: [foot_r_front, foot_l, hand_l],       vrp: [0.30, 0.00, 0.90]}  # σ4 across the obstacle
  - {contacts: [foot_l, hand_l],                     vrp: [0.04, 0.10, 0.90]}  # σ5 right foot swings back
  - {contacts: [foot_r_back, foot_l, hand_l],        vrp: [0.03, 0.02, 0.90]}  # σ6 back behind it
  - {contacts: [foot_r_back, foot_l],                vrp: [0.03, 0.00, 0.90]}  # σ7 hand released

x0: [0.03, 0.00, 0.90]

# The swing foot lifts to 20 cm close to the obstacle, crosses it level, and descends; the
# via points keep the sole (x from -0.05 to 0.11 m about the ankle) clear of the sphere.
swings:
  - {limb: foot_r, from: foot_r_back, to: foot_r_front, via: [[0.12, -0.113, 0.20], [0.43, -0.113, 0.20]]}
  - {limb: foot_r, from: foot_r_front, to: foot_r_back, via: [[0.43, -0.113, 0.20], [0.12, -0.113, 0.20]]}
