# Unitree G1 (29 DoF), from its URDF in example-robot-data 6.0.0 (pip install example-robot-data==6.0.0;
# the URDF is found under a search root: `mcdcm robot scenarios/robots/g1.yaml --robot-path
# <site-packages>/cmeel.prefix/share`, or MCDCM_ROBOT_PATH). Format: docs/urdf-robots.md.
# SI units: m, kg, N, N·m, rad; degrees only where the key ends in _deg.
# The contact limits and the hands' contact frames are first values, not yet tuned on a run.
name: G1
urdf: package://example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf
base_link: pelvis
gravity: 9.81
# Standing with slightly bent knees (the posture the robot's own controllers start from).
nominal_posture:
  left_hip_pitch_joint: -0.1
  left_knee_joint: 0.3
  left_ankle_pitch_joint: -0.2
  right_hip_pitch_joint: -0.1
  right_knee_joint: 0.3
  right_ankle_pitch_joint: -0.2
end_effectors:
  # The sole: the four collision spheres of the ankle-roll link (radius 5 mm, centres at z = -0.03
  # m, x from -0.05 to 0.12 m, y from -0.025/-0.03 to 0.025/0.03 m).
  foot_r:
    link: right_ankle_roll_link
    # The planning model's hip: the roll joint, about which the leg swings sideways (the pitch
    # joint sits 5 cm inboard of it; measured from there the sole, kept flat, could not move
    # inward at all, docs/urdf-robots.md).
    root_joint: right_hip_roll_joint
    contact_frame: {xyz: [0.0, 0.0, -0.035]}
    mu: 0.4
    fz_min: 10
    fz_max: 400
    tau_z_max: 3
    cop_min: [-0.05, -0.025]
    cop_max: [0.12, 0.025]
    v_max_cap: [0.5, 0.5, 0.5]   # m/s, the swing speeds TORO's Table I allows; the joints allow more
  foot_l:
    link: left_ankle_roll_link
    root_joint: left_hip_roll_joint
    contact_frame: {xyz: [0.0, 0.0, -0.035]}
    mu: 0.4
    fz_min: 10
    fz_max: 400
    tau_z_max: 3
    cop_min: [-0.05, -0.025]
    cop_max: [0.12, 0.025]
    v_max_cap: [0.5, 0.5, 0.5]
  # The rubber hand pushing along the forearm (the link's +x): contact z = -x of the link.
  hand_r:
    link: right_rubber_hand
    contact_frame: {xyz: [0.03, 0.0, 0.0], rpy_deg: [0, -90, 0]}
    mu: 0.4
    fz_min: 5
    fz_max: 40
    tau_z_max: 1
    cop_min: [-0.015, -0.015]
    cop_max: [0.015, 0.015]
    v_max_cap: [0.75, 0.75, 0.75]
  hand_l:
    link: left_rubber_hand
    contact_frame: {xyz: [0.03, 0.0, 0.0], rpy_deg: [0, -90, 0]}
    mu: 0.4
    fz_min: 5
    fz_max: 40
    tau_z_max: 1
    cop_min: [-0.015, -0.015]
    cop_max: [0.015, 0.015]
    v_max_cap: [0.75, 0.75, 0.75]
