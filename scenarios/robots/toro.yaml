# DLR TORO, simplified planning model of Mesesan et al., Sec. V and Table I.
# SI units: m, s, kg, N, N·m. Angles in degrees where the key ends in _deg.
# Limbs are RRP chains: alpha about the body y axis, beta about the rotated x axis, d along the
# resulting -z axis (eq. 23). Table I gives one joint range per limb pair; the ranges are read as
# written for the right limbs and mirrored (beta -> -beta) for the left ones, so that positive beta
# moves a limb towards +y on both sides.
name: TORO
mass: 76.4        # kg, whole robot
gravity: 9.81     # m/s^2, along -z
dz_vrp: 0.9       # m, b = sqrt(dz_vrp / g)
limbs:
  foot_r:
    joint_offset: [0.0, -0.113, 0.0]          # m, hip relative to the CoM
    q_min: {alpha_deg: -45, beta_deg: -20, d: 0.7}
    q_max: {alpha_deg: 60, beta_deg: 45, d: 1.1}
    v_max: [0.5, 0.5, 0.5]                    # m/s
    mu: 0.4
    fz_min: 50                                # N
    fz_max: 900                               # N
    tau_z_max: 9                              # N·m
    cop_min: [-0.05, -0.035]                  # m, sole in the contact frame
    cop_max: [0.11, 0.035]
  foot_l:
    joint_offset: [0.0, 0.113, 0.0]
    q_min: {alpha_deg: -45, beta_deg: -45, d: 0.7}
    q_max: {alpha_deg: 60, beta_deg: 20, d: 1.1}
    v_max: [0.5, 0.5, 0.5]
    mu: 0.4
    fz_min: 50
    fz_max: 900
    tau_z_max: 9
    cop_min: [-0.05, -0.035]
    cop_max: [0.11, 0.035]
  hand_r:
    joint_offset: [0.0, -0.25, 0.45]          # m, shoulder relative to the CoM
    q_min: {alpha_deg: -180, beta_deg: -90, d: 0.25}
    q_max: {alpha_deg: 180, beta_deg: 30, d: 0.8}
    v_max: [0.75, 0.75, 0.75]
    mu: 0.4
    fz_min: 20
    fz_max: 50
    tau_z_max: 5
    cop_min: [-0.025, -0.025]
    cop_max: [0.025, 0.025]
  hand_l:
    joint_offset: [0.0, 0.25, 0.45]
    q_min: {alpha_deg: -180, beta_deg: -30, d: 0.25}
    q_max: {alpha_deg: 180, beta_deg: 90, d: 0.8}
    v_max: [0.75, 0.75, 0.75]
    mu: 0.4
    fz_min: 20
    fz_max: 50
    tau_z_max: 5
    cop_min: [-0.025, -0.025]
    cop_max: [0.025, 0.025]
