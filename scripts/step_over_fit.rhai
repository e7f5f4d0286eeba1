// Paper Fig. 6 fitted to any robot's planning model: with the left hand on a support, the right
// foot steps forward over a sphere and back again (7 stances, 13 segments). The geometry comes
// from the robot file (its joint offsets, RRP ranges and soles), so a robot derived from its URDF
// (`mcdcm robot DESCRIPTION --derive`) needs nothing else:
//
//   mcdcm plan scripts/step_over_fit.rhai [--param robot=../scenarios/robots/g1_model.yaml]
//   mcdcm run scripts/step_over_fit.rhai --param robot=../scenarios/robots/g1_model.yaml \
//       --urdf-robot scenarios/robots/g1.yaml
//
// The rules (SI units: m, s; angles typed in degrees where the name says so), o the hip's
// offset from the CoM, [d_min, d_max] the legs' d range, α and β their angle ranges:
// - stance: the legs at 70 % of their d range (d_s), the CoM over the soles' middle; the feet
//   under the hips, or closer together where σ3 needs it: with the CoM over the left sole the
//   right hip is that far left of the right foot, at most d_s tan(0.8 |β_min|);
// - lift room: d_s − d_min − 1 cm; the swing clears the sphere's top by min(5 cm, half the room),
//   and the sphere's radius is at most the rest, and at most the paper's 0.15 m scaled by the CoM
//   height over TORO's 0.9 m (`radius_max`);
// - σ3 (left foot and hand): the VRP 30 % of the way from the sole's middle to its toe, 30 % of
//   the sole's half width inside its centre line;
// - step length L: the soles `clearance` (1.5 cm) from the sphere on both sides; at most 70 % of
//   the legs' reach in σ4 (the back foot 80 % of α_max behind its hip, the front one 80 % of
//   |α_min| ahead of it); at most what the swing leg reaches at the end of σ3, with d 5 mm short
//   of d_max and the CoM halfway on from σ3's VRP to σ4's; then 5 % shorter until the plan is
//   feasible (at most 6 times). The radius fills the gap between the soles;
// - VRPs: σ1 and σ7 over the soles' middle; σ2 and σ6 15 % of the way to the left foot; σ4
//   halfway between the feet, or as far forward as the back foot reaches;
// - hand: from the shoulder at σ2 at α = −30° (forward and down), β = 30° (outward; both clamped
//   into the ranges with a 2.5° margin) and 95 % of its d range, on a table whose top is where
//   it lands, the hand frame turned `hand_yaw_deg` (−45°) about the normal;
// - swing: up almost vertically (5 % of the step ahead of the back contact), across at the lift
//   height, down from 10 % of the step short of the front contact.
// The planner finds the transitions and durations.

let robot = param("robot", "../scenarios/robots/toro.yaml");
let clearance = param("clearance", 0.015);       // m, sphere to each sole, horizontally
let hand_yaw_deg = param("hand_yaw_deg", -45.0); // degrees, the hand frame about the table's normal
let m = robot_model(robot);

fn clamp(x, lo, hi) { if x < lo { lo } else if x > hi { hi } else { x } }
fn min2(a, b) { if a < b { a } else { b } }

let foot = m.limbs.foot_r;
let hand = m.limbs.hand_l;
let margin = 2.5 * PI() / 180.0;

// Stance.
let d_leg = foot.q_min[2] + 0.7 * (foot.q_max[2] - foot.q_min[2]);
let height = d_leg - foot.joint_offset.z;               // CoM height (m)
let heel = foot.cop_min[0];
let toe = foot.cop_max[0];
let half_width = 0.5 * (foot.cop_max[1] - foot.cop_min[1]);
let sole_x = 0.5 * (heel + toe);
let sway = d_leg * (-0.8 * foot.q_min[1]).tan();
let y_foot = min2(foot.joint_offset.y.abs(), sway + 0.3 * half_width);

// Lift.
let room = d_leg - foot.q_min[2] - 0.01;
if room <= 0.02 { throw `${m.name}: the legs' d range leaves ${room} m to lift a foot`; }
let lift_clearance = min2(0.05, 0.5 * room);
let scale = height / 0.9;                               // TORO's CoM height is 0.9 m
// At most the paper's 0.15 m, scaled by the CoM height.
let radius_max = param("radius_max", 0.15 * scale);     // m
let r_lift = min2(room - lift_clearance, radius_max);

// Step length.
let x_single = sole_x + 0.3 * (toe - sole_x);           // σ3's VRP x
let behind = d_leg * (0.8 * foot.q_max[0]).tan();       // back foot behind its hip (α > 0)
let ahead = d_leg * (-0.8 * foot.q_min[0]).tan();       // front foot ahead of its hip (α < 0)
let across_max = behind - foot.joint_offset.x;          // σ4's VRP x at most
let reach_d = ((foot.q_max[2] - 0.005) * (foot.q_max[2] - 0.005) - d_leg * d_leg).sqrt();
let reach_l = x_single + foot.joint_offset.x + reach_d;
// L ≤ reach_l + (x_4 − x_3) / 2 with x_4 = min(L / 2, across_max).
let l_reach = (reach_l - 0.5 * x_single) / 0.75;
if 0.5 * l_reach > across_max { l_reach = reach_l + 0.5 * (across_max - x_single); }
let length = min2(min2(toe - heel + 2.0 * (r_lift + clearance), 0.7 * (behind + ahead)), l_reach);

// Hand on the table, from the shoulder at σ2.
let with_hand = vec3(sole_x, 0.15 * y_foot, height);
let alpha = clamp(-30.0 * PI() / 180.0, hand.q_min[0] + margin, hand.q_max[0] - margin);
let beta = clamp(30.0 * PI() / 180.0, hand.q_min[1] + margin, hand.q_max[1] - margin);
let d_arm = min2(hand.q_min[2] + 0.95 * (hand.q_max[2] - hand.q_min[2]), 0.65 * height);
let shoulder = with_hand + hand.joint_offset;
let p_hand = shoulder + vec3(-d_arm * alpha.sin() * beta.cos(), d_arm * beta.sin(), -d_arm * alpha.cos() * beta.cos());

let g = #{
    name: m.name, robot: robot, clearance: clearance, r_lift: r_lift,
    lift_clearance: lift_clearance, height: height, heel: heel, toe: toe, sole_x: sole_x,
    y_foot: y_foot, on_left: vec3(x_single, y_foot - 0.3 * half_width, height),
    across_max: across_max, with_hand: with_hand, p_hand: p_hand, hand_yaw_deg: hand_yaw_deg,
    table: vec3(0.3 * scale, 0.3 * scale, p_hand.z),
    table_centre: vec3(p_hand.x, p_hand.y + 0.1 * scale, 0.5 * p_hand.z),
};

// The scenario for step length `length`.
fn build(g, length) {
    let r = min2(0.5 * (length - (g.toe - g.heel)) - g.clearance, g.r_lift);
    if r <= 0.005 {
        throw `${g.name}: no room for an obstacle: a step of ${length} m between the soles and a lift bound of ${g.r_lift} m leave a sphere of radius ${r} m (at least 5 mm needed)`;
    }
    let lift = r + g.lift_clearance;
    let x_o = 0.5 * (g.toe + length + g.heel);           // sphere centre, midway between the soles
    let y = g.y_foot;

    let s = scenario("step_over_fit");
    s.describe(`Step over a spherical obstacle and back, left hand on a support (paper Fig. 6), fitted to ${g.name}`);
    s.robot(g.robot);
    s.seed(1);
    // Algorithm 2 visits the longest segments first (see scenarios/step_over.yaml).
    s.planner(#{ improve_order: "longest_first" });
    s.ground(0.0);
    s.sphere("obstacle", vec3(x_o, -y, 0.0), r);
    s.box("support", g.table_centre, g.table);

    let back = s.contact("foot_r_back", "foot_r", vec3(0.0, -y, 0.0));
    let front = s.contact("foot_r_front", "foot_r", vec3(length, -y, 0.0));
    let left = s.contact("foot_l", "foot_l", vec3(0.0, y, 0.0));
    let hand_l = s.contact("hand_l", "hand_l", g.p_hand, rpy(deg(0), deg(0), deg(g.hand_yaw_deg)));

    let stand = vec3(g.sole_x, 0.0, g.height);
    let across = vec3(min2(0.5 * length, g.across_max), 0.0, g.height);
    s.stance([back, left], stand);               // σ1 stand
    s.attach(hand_l, g.with_hand);               // σ2 hand on the support
    s.step(back, front, g.on_left, across);      // σ3 swing forward, σ4 across the obstacle
    s.step(front, back, g.on_left, g.with_hand); // σ5 swing back, σ6 behind it
    s.release(hand_l, stand);                    // σ7 hand released
    s.x0(stand);

    let up = vec3(0.05 * length, -y, lift);
    let down = vec3(0.9 * length, -y, lift);
    s.swing(back, front, [up, down]);
    s.swing(front, back, [down, up]);
    print(`${g.name}: CoM at ${g.height} m, feet at ±${y} m, step ${length} m over a sphere of radius ${r} m at x = ${x_o} m, swing ${lift} m high, σ3 VRP ${g.on_left}, hand at ${g.p_hand}`);
    s
}

let s = build(g, length);
let tries = 1;
while tries < 6 {
    let p = s.plan();
    if p.feasible { break; }
    print(`${m.name}: a step of ${length} m is infeasible (${p.failure}); 5 % shorter`);
    length *= 0.95;
    s = build(g, length);
    tries += 1;
}
s
