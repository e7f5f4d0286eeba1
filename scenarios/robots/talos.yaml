# PAL Talos (32 DoF), from talos_reduced.urdf in example-robot-data 6.0.0 (found under a search
# root, see g1.yaml). Format: docs/urdf-robots.md. SI units; degrees only where the key ends in _deg.
# The contact limits and the hands' contact frames are first values, not yet tuned on a run.
name: Talos
urdf: package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
base_link: base_link
gravity: 9.81
# The grippers do not take part in contacts: held shut.
locked_joints:
  gripper_left_joint: 0.0
  gripper_right_joint: 0.0
# Half-sitting, Talos's reference posture.
nominal_posture:
  leg_left_3_joint: -0.411354
  leg_left_4_joint: 0.859395
  leg_left_5_joint: -0.448041
  leg_left_6_joint: -0.001708
  leg_right_3_joint: -0.411354
  leg_right_4_joint: 0.859395
  leg_right_5_joint: -0.448041
  leg_right_6_joint: -0.001708
  torso_2_joint: 0.006761
  arm_left_1_joint: 0.25847
  arm_left_2_joint: 0.173046
  arm_left_3_joint: -0.0002
  arm_left_4_joint: -0.525366
  arm_left_7_joint: 0.1
  arm_right_1_joint: -0.25847
  arm_right_2_joint: -0.173046
  arm_right_3_joint: 0.0002
  arm_right_4_joint: -0.525366
  arm_right_7_joint: 0.1
end_effectors:
  # The sole frame the URDF defines 0.107 m below the ankle; the foot's box is 0.21 x 0.13 m.
  foot_r:
    link: right_sole_link
    contact_frame: {xyz: [0.0, 0.0, 0.0]}
    mu: 0.4
    fz_min: 30
    fz_max: 1100
    tau_z_max: 10
    cop_min: [-0.105, -0.065]
    cop_max: [0.105, 0.065]
    v_max_cap: [0.5, 0.5, 0.5]   # m/s, the swing speeds TORO's Table I allows; the joints allow more
  foot_l:
    link: left_sole_link
    contact_frame: {xyz: [0.0, 0.0, 0.0]}
    mu: 0.4
    fz_min: 30
    fz_max: 1100
    tau_z_max: 10
    cop_min: [-0.105, -0.065]
    cop_max: [0.105, 0.065]
    v_max_cap: [0.5, 0.5, 0.5]
  # The closed gripper pushing along the wrist's -z: contact z = +z of the link, at its tip.
  hand_r:
    link: gripper_right_base_link
    contact_frame: {xyz: [0.0, 0.0, -0.1]}
    mu: 0.4
    fz_min: 10
    fz_max: 100
    tau_z_max: 2
    cop_min: [-0.02, -0.02]
    cop_max: [0.02, 0.02]
    v_max_cap: [0.75, 0.75, 0.75]
  hand_l:
    link: gripper_left_base_link
    contact_frame: {xyz: [0.0, 0.0, -0.1]}
    mu: 0.4
    fz_min: 10
    fz_max: 100
    tau_z_max: 2
    cop_min: [-0.02, -0.02]
    cop_max: [0.02, 0.02]
    v_max_cap: [0.75, 0.75, 0.75]
