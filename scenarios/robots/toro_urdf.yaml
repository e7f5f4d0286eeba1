# DLR TORO as a URDF robot: the plant's URDF that `mcdcm export --urdf` writes (toro.urdf beside this
# file, kept equal to the generator's output by crates/cli/tests/cli_robot.rs), described like any
# other humanoid (docs/urdf-robots.md). `mcdcm robot scenarios/robots/toro_urdf.yaml` derives the
# planning model from it; it comes out as Table I (robots/toro.yaml) to within a grid step.
# SI units: m, kg, N, N·m, rad; degrees only where the key ends in _deg.
name: TORO
urdf: toro.urdf
base_link: torso
gravity: 9.81
# Standing with the CoM over the feet: legs straight down (d = 0.9 m), arms hanging (d = 0.5 m).
nominal_posture:
  foot_r_d: 0.9
  foot_l_d: 0.9
  hand_r_d: 0.5
  hand_l_d: 0.5
end_effectors:
  foot_r:
    link: foot_r_gamma3_link
    contact_frame: {xyz: [0, 0, 0]}
    mu: 0.4
    fz_min: 50
    fz_max: 900
    tau_z_max: 9
    cop_min: [-0.05, -0.035]
    cop_max: [0.11, 0.035]
    v_max_cap: [0.5, 0.5, 0.5]      # m/s; the URDF's joint velocity limits (100) are no limits
  foot_l:
    link: foot_l_gamma3_link
    contact_frame: {xyz: [0, 0, 0]}
    mu: 0.4
    fz_min: 50
    fz_max: 900
    tau_z_max: 9
    cop_min: [-0.05, -0.035]
    cop_max: [0.11, 0.035]
    v_max_cap: [0.5, 0.5, 0.5]
  hand_r:
    link: hand_r_gamma3_link
    contact_frame: {xyz: [0, 0, 0]}
    mu: 0.4
    fz_min: 20
    fz_max: 50
    tau_z_max: 5
    cop_min: [-0.025, -0.025]
    cop_max: [0.025, 0.025]
    v_max_cap: [0.75, 0.75, 0.75]
  hand_l:
    link: hand_l_gamma3_link
    contact_frame: {xyz: [0, 0, 0]}
    mu: 0.4
    fz_min: 20
    fz_max: 50
    tau_z_max: 5
    cop_min: [-0.025, -0.025]
    cop_max: [0.025, 0.025]
    v_max_cap: [0.75, 0.75, 0.75]
