// Paper Fig. 6 as a script: with the left hand on a support, the right foot steps forward over a
// spherical obstacle and back again (7 stances, 13 segments). At the paper's values (radius
// 0.15 m, step length 0.55 m) it builds the same scenario as scenarios/step_over.yaml.
//
//   mcdcm plan scripts/step_over.rhai [--param radius=0.15] [--param length=0.55]
//
// SI units (m). The obstacle's centre lies on the ground, halfway between the ankles shifted by
// 2.5 cm, x_o = (length + 0.05) / 2; the swing rises 5 cm above its top.

let r = param("radius", 0.15);        // m, obstacle radius
let length = param("length", 0.55);   // m, step length (ankle to ankle)
if r <= 0.0 || length <= 2.0 * r { throw `need 0 < radius < length / 2, got radius ${r}, length ${length}`; }

let x_o = (length + 0.05) / 2.0;      // m, obstacle centre
let lift = r + 0.05;                  // m, swing height

let s = scenario("step_over");
s.describe("Step over a spherical obstacle and back, left hand on a support (paper Fig. 6)");
s.robot("../scenarios/robots/toro.yaml");
s.seed(1);
// Algorithm 2 visits the longest segments first (see scenarios/step_over.yaml).
s.planner(#{ improve_order: "longest_first" });

s.ground(0.0);
s.sphere("obstacle", vec3(x_o, -0.113, 0.0), r);
s.box("support", vec3(0.25, 0.55, 0.425), vec3(0.30, 0.30, 0.85));

let back  = s.contact("foot_r_back",  "foot_r", vec3(0.0, -0.113, 0.0));
let front = s.contact("foot_r_front", "foot_r", vec3(length, -0.113, 0.0));
let left  = s.contact("foot_l",       "foot_l", vec3(0.0, 0.113, 0.0));
let hand  = s.contact("hand_l",       "hand_l", top_of(vec3(0.25, 0.55, 0.425), vec3(0.30, 0.30, 0.85)) - vec3(0, 0.10, 0));

// One VRP per stance: the CoM rest position of that stance.
let stand     = vec3(0.03, 0.00, 0.90);
let with_hand = vec3(0.03, 0.02, 0.90);
let on_left   = vec3(0.04, 0.10, 0.90);
let across    = vec3(x_o, 0.00, 0.90);

s.stance([back, left], stand);            // σ1 stand
s.attach(hand, with_hand);                // σ2 hand on the support
s.step(back, front, on_left, across);     // σ3 swing forward, σ4 across the obstacle
s.step(front, back, on_left, with_hand);  // σ5 swing back, σ6 behind it
s.release(hand, stand);                   // σ7 hand released
s.x0(stand);

// The sole (x from -0.05 to 0.11 m about the ankle) clears the sphere: lift close to it,
// cross level, descend.
let up   = vec3(x_o - r - 0.03, -0.113, lift);
let down = vec3(x_o + r - 0.02, -0.113, lift);
s.swing(back, front, [up, down]);
s.swing(front, back, [down, up]);
s
