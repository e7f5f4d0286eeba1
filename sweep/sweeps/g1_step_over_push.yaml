# G1's push-recovery map on its step_over (scenarios/g1/step_over.yaml), run on G1's RobotDcm
# FMU (its own rapier tree inside the FMU; pack it with `cargo run --release -p mcdcm-fmu --bin
# mcdcm-fmu-package -- --robot scenarios/robots/g1.yaml`): a horizontal push on the base body,
# 4 onset times x 8 directions x 8 impulses = 256 cases, each the whole run (as `mcdcm run`:
# the plan + 1 s, at least 5 s after the push, and longer by the time the plan's clock waited).
#
# The onsets come from the plan (`mcdcm plan scenarios/g1/step_over.yaml`, seed 1): stances
# sigma1 [0, 0.310) s feet only, sigma2 [0.310, 0.770) s feet + left hand, sigma3
# [0.770, 2.047) s left foot + left hand (the right foot swings), sigma4 [2.047, 2.553) s both
# feet (the right one in front) + left hand. Each push (0.1 s) lies inside one stance:
#   0.15 s  double support (sigma1)
#   0.50 s  hand support, both feet and the left hand (sigma2)
#   1.35 s  single support with the hand, mid-swing (sigma3)
#   2.25 s  after the swing: the right foot landed, hand still on (sigma4)
# The impulses are TORO's map's (step_over_push.yaml) scaled by the masses, 33.3 / 76.4 kg.
robot: scenarios/robots/g1.yaml
scenario: scenarios/g1/step_over.yaml
push:
  impulse_Ns: [1, 2, 4, 8, 12, 16, 20, 25]        # N·s
  direction_deg: {from: 0, to: 315, count: 8}     # degrees from +x (forward) towards +y (left)
  onset_s: [0.15, 0.5, 1.35, 2.25]                # s
  duration_s: 0.1                                 # s: force = impulse / 0.1 s, 10..250 N
