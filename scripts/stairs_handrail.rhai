// Up a flight of stairs with the left hand on a rail. Step-to gait: on each stair the right
// foot steps up, then the left foot joins it; the hand then slides forward along the rail
// (released, moved, placed again) while both feet stand. SI units (m); angles via deg()/rad().
//
//   mcdcm plan scripts/stairs_handrail.rhai [--param stairs=3] [--param rise=0.10] [--param run=0.30]
//
// Executed by `mcdcm run` (defaults) it meets the tracking limits of the paper scenarios (CoM RMS
// 0.7 mm, max 1.4 mm, tilt 0.75°, foot slip 0.7 mm, hand slip 2.9 mm, swing clearance 16 mm,
// timing 21 ms), but each hand touch-down on the rail is a 1-2 ms impact of up to 2.2 × the
// hand's f_z,max = 50 N (1.9 × with the longer plans of the paper's single pass of Algorithm 2):
// the planner shares a swing's duration among its pieces in proportion to their least
// durations, so the hand's last piece, the 5 cm descent onto the rail, takes only 0.125 s (peak
// 0.75 m/s) and the hand, lagging its reference by about 1.5 mm, meets the rail still moving.
// A slower hand (v_max 0.5 m/s) does not help (2.3 ×), nor does a 10 cm lift (3.1 × before).
// The forces settle within the 0.1 s force ramp.

let stairs = param("stairs", 3);      // number of stairs
let rise = param("rise", 0.10);       // m, height of each stair
let run = param("run", 0.30);         // m, depth of each tread
let clearance = param("clearance", 0.05); // m, sole above the stair edge during a swing
if stairs < 1 { throw `stairs must be ≥ 1, got ${stairs}`; }

const COM_Z = 0.9;        // m, CoM above the feet
const HIP_Y = 0.113;      // m
const SOLE_X = 0.03;      // m, sole centre ahead of the ankle
const RAIL_Y = 0.45;      // m, the rail runs along x at this y (left side)
const HAND_AHEAD = 0.25;  // m, hand this far ahead of the ankles
const HAND_N = 25.0;      // N, the hand's expected share of the support (20 … 50 N)
const WEIGHT = 749.5;     // N, m g of TORO

// CoM rest position over the feet, pulled towards the hand by its share of the weight.
fn rest(feet, hand) {
    let sum = vec3(0, 0, 0);
    for p in feet { sum += p; }
    let c = sum / feet.len() + vec3(global::SOLE_X, 0, global::COM_Z);
    if hand == () { return c; }
    let k = global::HAND_N / global::WEIGHT;
    let shifted = c + (hand - c) * k;
    vec3(shifted.x, shifted.y, c.z)
}

let slope = rad(atan(rise / run));
// The rail's top surface: its height over x follows the stairs, 0.85 m above the treads.
fn rail_z(x, rise, run) { 0.85 + (x - global::HAND_AHEAD) * rise / run }

let s = scenario("stairs_handrail");
s.describe(`${stairs} stairs of ${rise} m × ${run} m, left hand on a rail`);
s.robot("../scenarios/robots/toro.yaml");
s.seed(1);
s.planner(#{ improve_order: "longest_first" });
s.ground(0.0);
for k in 1..=stairs {
    // Stair k: tread centred 3 cm ahead of the ankle position k·run, top at k·rise.
    s.box(`stair_${k}`, vec3(k * run + SOLE_X, 0.0, k * rise / 2.0), vec3(run, 1.2, k * rise));
}
let rail_len = (stairs + 2) * run;
let rail_mid_x = rail_len / 2.0;
// The hand frame on the rail: its normal is the rail's top-surface normal.
let rail_n = vec3(-sin(slope.rad), 0, cos(slope.rad));
let on_rail = normal(rail_n);
// The rail's centre lies half its 4 cm thickness below the top surface along that normal (not
// vertically: 2 cm straight down put the top surface 1.1 mm above the hand contacts, and the
// hand hit it at 0.2 m/s before its touch-down, 213 N = 4.3 f_z,max).
s.box("rail", vec3(rail_mid_x, RAIL_Y, rail_z(rail_mid_x, rise, run)) - rail_n * 0.02,
      vec3(rail_len / cos(slope.rad), 0.04, 0.04), rpy(deg(0), -slope, deg(0)));

let r = vec3(0, -HIP_Y, 0);
let l = vec3(0, HIP_Y, 0);
let foot_r = s.contact("foot_r_0", "foot_r", r);
let foot_l = s.contact("foot_l_0", "foot_l", l);
let h = vec3(HAND_AHEAD, RAIL_Y, rail_z(HAND_AHEAD, rise, run));
let hand = s.contact("hand_l_0", "hand_l", h, on_rail);

s.stance([foot_r, foot_l], rest([r, l], ()));
s.attach(hand, rest([r, l], h));

for k in 1..=stairs {
    let z = k * rise;
    let edge = vec3(0, 0, z + clearance);   // swings cross the stair edge this high
    // Right foot up.
    let r2 = vec3(k * run, -HIP_Y, z);
    let next_r = s.contact(`foot_r_${k}`, "foot_r", r2);
    s.step(foot_r, next_r, rest([l], h), rest([r2, l], h));
    s.swing(foot_r, next_r, [vec3(r.x, r.y, 0) + edge, r2 + vec3(0, 0, clearance)]);
    // Left foot joins it.
    let l2 = mirror(r2);
    let next_l = s.contact(`foot_l_${k}`, "foot_l", l2);
    s.step(foot_l, next_l, rest([r2], h), rest([r2, l2], h));
    s.swing(foot_l, next_l, [vec3(l.x, l.y, 0) + edge, l2 + vec3(0, 0, clearance)]);
    r = r2; l = l2; foot_r = next_r; foot_l = next_l;
    // The hand slides forward along the rail.
    let h2 = vec3(k * run + HAND_AHEAD, RAIL_Y, rail_z(k * run + HAND_AHEAD, rise, run));
    let next_h = s.contact(`hand_l_${k}`, "hand_l", h2, on_rail);
    s.release(hand, rest([r, l], ()));
    s.attach(next_h, rest([r, l], h2));
    s.swing_lift(hand, next_h, 0.05);
    h = h2; hand = next_h;
}
s.release(hand, rest([r, l], ()));
s
