# iCub (IIT), from icub_reduced.urdf in example-robot-data 6.0.0 (the neck held fixed by that URDF;
# found under a search root, see g1.yaml): `mcdcm robot scenarios/robots/icub.yaml --robot-path
# <site-packages>/cmeel.prefix/share`. Format: docs/urdf-robots.md.
# SI units: m, kg, N, N·m, rad; degrees only where the key ends in _deg.
# The contact limits and the hands' contact frames are first values, not yet tuned on a run.
name: iCub
urdf: package://example-robot-data/robots/icub_description/robots/icub_reduced.urdf
# The URDF's root; root_link hangs from it by a fixed joint (the hips and the torso hang from that).
base_link: base_link
# iCub's root frame has x backward, y to the right, z up: turned half a turn about z, it is the
# planning model's x forward, y left, z up.
body_frame: {rpy_deg: [0, 0, 180]}
gravity: 9.81
nominal_posture:
  # Legs: the hips and knees of iCub's own half-sitting posture (its SRDF), the ankle pitch set so
  # the sole is flat under the upright base (ankle = hip + knee in this URDF's signs; the SRDF's
  # -0.028 leaves it 4° tilted), the hip and ankle rolls at 0 (each foot straight under its hip).
  # Bending the knees further (0.4-1.0 rad tried) widens d, but the box's alpha_max (how far the
  # flat sole reaches behind the hip) then falls from 10.7° to 1.7° or less, which leaves
  # wall_lean almost no lean.
  l_hip_pitch: 0.20944
  l_knee: -0.1745
  l_ankle_pitch: 0.03494
  r_hip_pitch: 0.20944
  r_knee: -0.1745
  r_ankle_pitch: 0.03494
  # Arms: raised forward, away from every joint limit. With the arms hanging (shoulder pitch 0,
  # 5° below its limit; roll at or near its 0 limit; the elbow within 30° of straight, its lower
  # limit 5.5°) the hand sits at the far end of its reach: no grid point of larger d exists, and
  # the solve towards d - 2 cm stalls with the shoulder pitch and roll (or the elbow) on their
  # limits, so the hand's box is its nominal point alone. Pitched 46° forward, abducted 29°,
  # turned 29° and with the elbow at 74°, the box spans 105° of alpha around the -75° at which
  # wall_lean puts the hands on the wall (docs/urdf-robots.md).
  l_shoulder_pitch: -0.8
  l_shoulder_roll: 0.5
  l_shoulder_yaw: 0.5
  l_elbow: 1.3
  r_shoulder_pitch: -0.8
  r_shoulder_roll: 0.5
  r_shoulder_yaw: 0.5
  r_elbow: 1.3
end_effectors:
  # The sole frame the URDF defines (l_sole, r_sole: x forward, z up, on the sole's plane); the
  # foot's collision mesh spans x from -0.029 to 0.127 m and y ±0.030 m in it (here 5 mm inset).
  foot_r:
    link: r_sole
    contact_frame: {xyz: [0.0, 0.0, 0.0]}
    mu: 0.4
    fz_min: 10
    fz_max: 350   # N, 1.25 times the weight (28.3 kg), as Talos's 1100 N is
    tau_z_max: 2
    cop_min: [-0.025, -0.025]
    cop_max: [0.12, 0.025]
    v_max_cap: [0.5, 0.5, 0.5]   # m/s, the swing speeds TORO's Table I allows; the joints allow more
  foot_l:
    link: l_sole
    contact_frame: {xyz: [0.0, 0.0, 0.0]}
    mu: 0.4
    fz_min: 10
    fz_max: 350
    tau_z_max: 2
    cop_min: [-0.025, -0.025]
    cop_max: [0.12, 0.025]
    v_max_cap: [0.5, 0.5, 0.5]
  # The hand pushing along the forearm, as G1's: the hand link's collision mesh runs from the wrist
  # along +x to 0.069 m, y from 0.008 to 0.032 m, z ±0.032 m; the contact is the middle of its far
  # face, z = -x of the link (into the limb), x = z of the link. The longer lever, compared with
  # the wrist's origin, lets the wrist add to the hand's reach.
  hand_r:
    link: r_hand
    contact_frame: {xyz: [0.069, 0.02, 0.0], rpy_deg: [0, -90, 0]}
    mu: 0.4
    fz_min: 5
    fz_max: 30
    tau_z_max: 1
    cop_min: [-0.03, -0.01]
    cop_max: [0.03, 0.01]
    v_max_cap: [0.75, 0.75, 0.75]
  hand_l:
    link: l_hand
    contact_frame: {xyz: [0.069, 0.02, 0.0], rpy_deg: [0, -90, 0]}
    mu: 0.4
    fz_min: 5
    fz_max: 30
    tau_z_max: 1
    cop_min: [-0.03, -0.01]
    cop_max: [0.03, 0.01]
    v_max_cap: [0.75, 0.75, 0.75]
