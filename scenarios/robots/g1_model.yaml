# G1: the simplified planning model (Sec. V, Table I's form), derived by `mcdcm robot`
# from scenarios/robots/g1.yaml and its URDF package://example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf
# at the nominal posture (docs/urdf-robots.md). SI units; angles in degrees where the key ends in _deg.
# Each box: every grid point reached by the limb's chain; measured between them:
#   foot_r: 200 of 200 random points inside reached, 300 of 1878 reached points around it inside (300 grid points, sole held flat)
#   foot_l: 200 of 200 random points inside reached, 300 of 1878 reached points around it inside (300 grid points, sole held flat)
#   hand_r: 200 of 200 random points inside reached, 34992 of 53992 reached points around it inside (34992 grid points, orientation free)
#   hand_l: 200 of 200 random points inside reached, 34992 of 53993 reached points around it inside (34992 grid points, orientation free)
name: G1
mass: 33.34114202
gravity: 9.81
dz_vrp: 0.697003781497807
limbs:
  foot_r:
    joint_offset: [-0.021656164492179344, -0.11653426097079862, -0.04581440147767056]
    q_min: {alpha_deg: -32.44630276156568, beta_deg: -10.180583891396537, d: 0.5518399546909246}
    q_max: {alpha_deg: 12.553697238434317, beta_deg: 9.81941610860346, d: 0.6518399546909246}
    v_max: [0.5, 0.5, 0.5]
    mu: 0.4
    fz_min: 10
    fz_max: 400
    tau_z_max: 3
    cop_min: [-0.05, -0.025]
    cop_max: [0.12, 0.025]
  foot_l:
    joint_offset: [-0.021656164492179344, 0.11636973902920138, -0.04581440147767056]
    q_min: {alpha_deg: -32.44630276156568, beta_deg: -9.81941610860346, d: 0.5518399546909246}
    q_max: {alpha_deg: 12.553697238434317, beta_deg: 10.180583891396537, d: 0.6518399546909246}
    v_max: [0.5, 0.5, 0.5]
    mu: 0.4
    fz_min: 10
    fz_max: 400
    tau_z_max: 3
    cop_min: [-0.05, -0.025]
    cop_max: [0.12, 0.025]
  hand_r:
    joint_offset: [-0.024704789530324962, -0.10029226097079862, 0.37897840041752445]
    q_min: {alpha_deg: -179.07569175255816, beta_deg: -88.72765996043725, d: 0.05892633102313127}
    q_max: {alpha_deg: 85.92430824744181, beta_deg: 86.27234003956274, d: 0.3989263310231313}
    v_max: [0.75, 0.75, 0.75]
    mu: 0.4
    fz_min: 5
    fz_max: 40
    tau_z_max: 1
    cop_min: [-0.015, -0.015]
    cop_max: [0.015, 0.015]
  hand_l:
    joint_offset: [-0.024704789530324962, 0.10013773902920138, 0.37897840041752445]
    q_min: {alpha_deg: -179.07569175255816, beta_deg: -86.27234003956274, d: 0.05892633102313127}
    q_max: {alpha_deg: 85.92430824744181, beta_deg: 88.72765996043725, d: 0.3989263310231313}
    v_max: [0.75, 0.75, 0.75]
    mu: 0.4
    fz_min: 5
    fz_max: 40
    tau_z_max: 1
    cop_min: [-0.015, -0.015]
    cop_max: [0.015, 0.015]
