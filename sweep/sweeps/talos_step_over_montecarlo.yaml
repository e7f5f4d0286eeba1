# Talos's Monte-Carlo over the plant's model errors on its step_over: the shipped TORO draws
# (step_over_montecarlo.yaml) scaled to Talos's size, run on Talos's RobotDcm FMU (its own
# rapier tree inside the FMU). Pack that FMU with
#   cargo run --release -p mcdcm-fmu --bin mcdcm-fmu-package -- --robot scenarios/robots/talos.yaml
# (needs example-robot-data; MCDCM_ROBOT_PATH or --robot-path, docs/urdf-robots.md). No push;
# each case the whole run (the plan + 1 s). The controller and the planner keep their nominal
# model; only the simulated robot differs.
robot: scenarios/robots/talos.yaml
scenario: scenarios/talos/step_over.yaml
model:
  friction: {uniform: [0.3, 0.8]}            # Coulomb mu of every contact (the nominal plant: 0.4)
  mass_scale: {uniform: [0.9, 1.1]}          # every body's mass and inertia, +-10 %
  # Whole-body CoM shift (m) per axis, drawn independently: TORO's 1 cm scaled by Talos's CoM
  # height over TORO's (0.82 m / 0.90 m).
  com_offset_m: {uniform: [-0.0091, 0.0091]}
samples: 500
sample_seed: 24                              # numpy default_rng seed of the draws
