// Paper Fig. 5 fitted to any robot's planning model: standing in front of a wall, the robot leans
// forward until both hands touch it, holds the lean with four contacts, and returns upright. The
// geometry comes from the robot file (its joint offsets and RRP ranges), so a robot derived from
// its URDF (`mcdcm robot DESCRIPTION --derive`) needs nothing else:
//
//   mcdcm plan scripts/wall_lean_fit.rhai [--param robot=../scenarios/robots/g1_model.yaml]
//
// - stance: each foot under its hip (β = 0), the CoM at the height that puts each leg at the
//   middle of its d range, over the middle of the soles;
// - lean: as far as the toes + 5 cm, or as far as the feet's backward reach allows (80 % of
//   α_max), whichever is less;
// - hands: from the shoulders at the lean, at α = −75° (forward, a little down) and β = 0, each
//   clamped into its range with a 2.5° margin, at the middle of the hand's d range; the wall's
//   face is where they land.
// The durations are the paper's ([1, 1.5, hold, 1.5, 1] s); the planner finds the transitions.
// SI units (m, s, rad).

let robot = param("robot", "../scenarios/robots/toro.yaml");
let hold = param("hold", 2.0);      // s, duration of the lean with four contacts
let m = robot_model(robot);

let foot = m.limbs.foot_r;
let hand = m.limbs.hand_r;
let margin = 2.5 * PI() / 180.0;
fn clamp(x, lo, hi) { if x < lo { lo } else if x > hi { hi } else { x } }
fn mid(a, b) { 0.5 * (a + b) }

let d_leg = mid(foot.q_min[2], foot.q_max[2]);
let height = d_leg - foot.joint_offset.z;                       // CoM height (m)
let sole_x = mid(foot.cop_min[0], foot.cop_max[0]);
let toe = foot.cop_max[0];
let reach_back = d_leg * (0.8 * foot.q_max[0]).tan() - foot.joint_offset.x;
let lean = if toe + 0.05 < reach_back { toe + 0.05 } else { reach_back };

let alpha = clamp(-75.0 * PI() / 180.0, hand.q_min[0] + margin, hand.q_max[0] - margin);
let beta = clamp(0.0, hand.q_min[1] + margin, hand.q_max[1] - margin);
let d_arm = mid(hand.q_min[2], hand.q_max[2]);
let shoulder = vec3(lean, 0.0, height) + hand.joint_offset;
let p_hand_r = shoulder + vec3(-d_arm * alpha.sin() * beta.cos(), d_arm * beta.sin(), -d_arm * alpha.cos() * beta.cos());
let wall = p_hand_r.x;

let s = scenario("wall_lean_fit");
s.describe(`Lean on a wall with both hands and return (paper Fig. 5), fitted to ${m.name}`);
s.robot(robot);
s.seed(1);
s.ground(0.0);
s.box("wall", vec3(wall + 0.10, 0.0, p_hand_r.z), vec3(0.20, 3.0, 2.0 * p_hand_r.z));

let p_foot_r = vec3(0.0, foot.joint_offset.y, 0.0);
let foot_r = s.contact("foot_r", "foot_r", p_foot_r);
let foot_l = s.contact("foot_l", "foot_l", vec3(0.0, m.limbs.foot_l.joint_offset.y, 0.0));
// Hand frames on the wall: the normal points out of the wall, towards the robot (-x).
let on_wall = normal(vec3(-1, 0, 0));
let hand_r = s.contact("hand_r", "hand_r", p_hand_r, on_wall);
let hand_l = s.contact("hand_l", "hand_l", mirror(p_hand_r), mirror(on_wall));

let upright = vec3(sole_x, 0.0, height);
s.stance([foot_r, foot_l], upright);                              // σ1 stand
s.stance([foot_r, foot_l, hand_r, hand_l], vec3(lean, 0.0, height)); // σ2 lean
s.stance([foot_r, foot_l], upright);                              // σ3 back upright
s.x0(upright);
s.durations([1.0, 1.5, hold, 1.5, 1.0]);
s
