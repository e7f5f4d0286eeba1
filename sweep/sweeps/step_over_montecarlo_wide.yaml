# The wider Monte-Carlo of issue 23 on step_over: 500 seeded draws, no push, each the whole run
# (stop time: the FMU's default experiment). Mass errors up to -20 % / +25 %, the torso CoM up to
# 3 cm off on each axis, friction from ice-like 0.25 to rubber-like 1.0. The controller and the
# planner keep their nominal model; only the simulated plant differs.
scenario: scenarios/step_over.yaml
model:
  friction: {uniform: [0.25, 1.0]}          # Coulomb mu of every contact (the nominal plant: 0.4)
  mass_scale: {uniform: [0.8, 1.25]}        # every body's mass and inertia
  com_offset_m: {uniform: [-0.03, 0.03]}    # torso CoM shift (m), each axis drawn independently
samples: 500
sample_seed: 23                             # numpy default_rng seed of the draws
