# The shipped Monte-Carlo (step_over_montecarlo.yaml: the same 500 draws) with the standing
# calibration (calibrate: true): each run starts with 4 s in which the torso bows 4° and back, so
# that the vertical part of the CoM offset is estimated; then the whole plan and 1 s after it.
# The controller and the planner keep their nominal model; only the simulated plant differs.
scenario: scenarios/step_over.yaml
model:
  friction: {uniform: [0.3, 0.8]}           # Coulomb mu of every contact (the nominal plant: 0.4)
  mass_scale: {uniform: [0.9, 1.1]}         # every body's mass and inertia, +-10 %
  com_offset_m: {uniform: [-0.02, 0.02]}    # torso CoM shift (m), each axis drawn independently
samples: 500
sample_seed: 15                             # numpy default_rng seed of the draws
calibrate: true                             # the standing calibration before the plan (crates/sim/src/calibration.rs)
