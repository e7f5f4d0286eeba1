# Talos: the simplified planning model (Sec. V, Table I's form), derived by `mcdcm robot`
# from scenarios/robots/talos.yaml and its URDF package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
# at the nominal posture (docs/urdf-robots.md). SI units; angles in degrees where the key ends in _deg.
# Each box: every grid point reached by the limb's chain; measured between them:
#   foot_r: 200 of 200 random points inside reached, 1176 of 3190 reached points around it inside (1176 grid points, sole held flat)
#   foot_l: 200 of 200 random points inside reached, 1176 of 3190 reached points around it inside (1176 grid points, sole held flat)
#   hand_r: 200 of 200 random points inside reached, 3128 of 74894 reached points around it inside (3128 grid points, orientation free)
#   hand_l: 200 of 200 random points inside reached, 3128 of 74894 reached points around it inside (3128 grid points, orientation free)
name: Talos
mass: 90.27219199999999
gravity: 9.81
dz_vrp: 0.876683412849665
limbs:
  foot_r:
    joint_offset: [-0.01683609998547067, -0.08623738429120373, -0.12846138989296227]
    q_min: {alpha_deg: -45.85399144428593, beta_deg: -15.013993144759313, d: 0.508305164686808}
    q_max: {alpha_deg: 9.146008555714067, beta_deg: 14.986006855240685, d: 0.768305164686808}
    v_max: [0.5, 0.5, 0.5]
    mu: 0.4
    fz_min: 30
    fz_max: 1100
    tau_z_max: 10
    cop_min: [-0.105, -0.065]
    cop_max: [0.105, 0.065]
  foot_l:
    joint_offset: [-0.01683609998547067, 0.08376261570879628, -0.12846138989296227]
    q_min: {alpha_deg: -45.85399144428593, beta_deg: -15.013993144759313, d: 0.508305164686808}
    q_max: {alpha_deg: 9.146008555714067, beta_deg: 14.986006855240685, d: 0.768305164686808}
    v_max: [0.5, 0.5, 0.5]
    mu: 0.4
    fz_min: 30
    fz_max: 1100
    tau_z_max: 10
    cop_min: [-0.105, -0.065]
    cop_max: [0.105, 0.065]
  hand_r:
    joint_offset: [0.0047324400645116, -0.1587373842912037, 0.4467833076372003]
    q_min: {alpha_deg: -177.76315700102364, beta_deg: -30.05242741021777, d: 0.2741840479022369}
    q_max: {alpha_deg: -12.76315700102364, beta_deg: -15.052427410217767, d: 0.7141840479022369}
    v_max: [0.75, 0.75, 0.75]
    mu: 0.4
    fz_min: 10
    fz_max: 100
    tau_z_max: 2
    cop_min: [-0.02, -0.02]
    cop_max: [0.02, 0.02]
  hand_l:
    joint_offset: [0.0047324400645116, 0.1562626157087963, 0.4467833076372003]
    q_min: {alpha_deg: -177.76315700102364, beta_deg: 15.052427410217767, d: 0.2741840479022369}
    q_max: {alpha_deg: -12.76315700102364, beta_deg: 30.05242741021777, d: 0.7141840479022369}
    v_max: [0.75, 0.75, 0.75]
    mu: 0.4
    fz_min: 10
    fz_max: 100
    tau_z_max: 2
    cop_min: [-0.02, -0.02]
    cop_max: [0.02, 0.02]
