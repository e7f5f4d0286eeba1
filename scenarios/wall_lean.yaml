# Paper Fig. 5: standing 62 cm in front of a wall, the robot leans forward until both hands
# touch the wall, holds the lean for 2 s with four contacts, and returns to its initial posture.
# The paper chose the segment durations by hand; so does this file (the planner then only finds
# the contact transitions and checks feasibility). SI units; angles in degrees only in _deg keys.
name: wall_lean
description: Lean on a wall with both hands and return (paper Fig. 5)
robot: robots/toro.yaml
seed: 1

environment:
  - {type: ground, height: 0.0}
  # The wall's face is the plane x = 0.62 m, 62 cm in front of the ankles.
  - {type: box, name: wall, center: [0.72, 0.0, 1.0], size: [0.20, 3.0, 2.0]}

contacts:
  foot_r: {limb: foot_r, position: [0.0, -0.113, 0.0]}
  foot_l: {limb: foot_l, position: [0.0,  0.113, 0.0]}
  # Hand frames on the wall: z axis (the normal) along -x, towards the robot.
  hand_r: {limb: hand_r, position: [0.62, -0.30, 1.20], rpy_deg: [0, -90, 0]}
  hand_l: {limb: hand_l, position: [0.62,  0.30, 1.20], rpy_deg: [0, -90, 0]}

stances:
  - {contacts: [foot_r, foot_l],                 vrp: [0.03, 0.0, 0.90]}  # σ1 stand
  - {contacts: [foot_r, foot_l, hand_r, hand_l], vrp: [0.16, 0.0, 0.90]}  # σ2 lean: CoM 5 cm past the toes
  - {contacts: [foot_r, foot_l],                 vrp: [0.03, 0.0, 0.90]}  # σ3 back upright

x0: [0.03, 0.0, 0.90]

# ν1, ν1→ν2, ν2 (the 2 s hold), ν2→ν3, ν3 (s).
durations: [1.0, 1.5, 2.0, 1.5, 1.0]
