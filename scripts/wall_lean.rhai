// Paper Fig. 5 as a script: standing in front of a wall, the robot leans forward until both
// hands touch it, holds the lean with four contacts, and returns upright. As in
// scenarios/wall_lean.yaml the segment durations are fixed by hand; the planner finds the
// contact transitions and checks feasibility.
//
//   mcdcm plan scripts/wall_lean.rhai [--param wall=0.62] [--param hold=2.0]
//
// SI units (m, s).

let wall = param("wall", 0.62);     // m, distance of the wall's face ahead of the ankles
let hold = param("hold", 2.0);      // s, duration of the lean with four contacts
let lean = param("lean", 0.16);     // m, x of the CoM rest position while leaning

let s = scenario("wall_lean");
s.describe("Lean on a wall with both hands and return (paper Fig. 5)");
s.robot("../scenarios/robots/toro.yaml");
s.seed(1);
s.ground(0.0);
s.box("wall", vec3(wall + 0.10, 0.0, 1.0), vec3(0.20, 3.0, 2.0));

let foot_r = s.contact("foot_r", "foot_r", vec3(0.0, -0.113, 0.0));
let foot_l = s.contact("foot_l", "foot_l", mirror(vec3(0.0, -0.113, 0.0)));
// Hand frames on the wall: the normal points out of the wall, towards the robot (-x).
let on_wall = normal(vec3(-1, 0, 0));
let p_hand_r = vec3(wall, -0.30, 1.20);
let hand_r = s.contact("hand_r", "hand_r", p_hand_r, on_wall);
let hand_l = s.contact(other_side("hand_r"), "hand_l", mirror(p_hand_r), mirror(on_wall));

let upright = vec3(0.03, 0.0, 0.90);
s.stance([foot_r, foot_l], upright);                      // σ1 stand
s.stance([foot_r, foot_l, hand_r, hand_l], vec3(lean, 0.0, 0.90)); // σ2 lean
s.stance([foot_r, foot_l], upright);                      // σ3 back upright
s.x0(upright);
// ν1, ν1→ν2, ν2 (the hold), ν2→ν3, ν3 (s).
s.durations([1.0, 1.5, hold, 1.5, 1.0]);
s
