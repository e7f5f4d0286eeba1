# Monte-Carlo over the plant's model errors on step_over: 500 seeded draws, no push, each the
# whole run (stop time: the FMU's default experiment). The controller and the planner keep
# their nominal model; only the simulated plant differs.
scenario: scenarios/step_over.yaml
model:
  friction: {uniform: [0.3, 0.8]}           # Coulomb mu of every contact (the nominal plant: 0.4)
  mass_scale: {uniform: [0.9, 1.1]}         # every body's mass and inertia, +-10 %
  com_offset_m: {uniform: [-0.02, 0.02]}    # torso CoM shift (m), each axis drawn independently
samples: 500
sample_seed: 15                             # numpy default_rng seed of the draws
