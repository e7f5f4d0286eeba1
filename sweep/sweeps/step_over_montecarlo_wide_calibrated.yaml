# The wider Monte-Carlo of issue 23 with the standing calibration (calibrate: true): the same
# 500 draws as step_over_montecarlo_wide.yaml, each run starting with 4 s in which the torso bows
# 4° and back, so that the vertical part of the CoM offset is estimated; then the whole plan and
# 1 s after it. Mass errors up to -20 % / +25 %, the torso CoM up to
# 3 cm off on each axis, friction from ice-like 0.25 to rubber-like 1.0. The controller and the
# planner keep their nominal model; only the simulated plant differs.
scenario: scenarios/step_over.yaml
model:
  friction: {uniform: [0.25, 1.0]}          # Coulomb mu of every contact (the nominal plant: 0.4)
  mass_scale: {uniform: [0.8, 1.25]}        # every body's mass and inertia
  com_offset_m: {uniform: [-0.03, 0.03]}    # torso CoM shift (m), each axis drawn independently
samples: 500
sample_seed: 23                             # numpy default_rng seed of the draws
calibrate: true                             # the standing calibration before the plan (crates/sim/src/calibration.rs)
