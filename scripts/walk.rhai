// Walk N flat steps forward, hands free: the feet alternate (right first), each step a
// single-support stance on the other foot followed by a double support. SI units (m).
//
//   mcdcm plan scripts/walk.rhai --param steps=6 [--param length=0.2]
//
// Parameters: steps (count), length (m, the distance the feet end apart along x after a step;
// every foot but the first moves twice that), lift (m, swing height above the ground).

let steps = param("steps", 4);
let length = param("length", 0.2);
let lift = param("lift", 0.06);
if steps < 1 { throw `steps must be ≥ 1, got ${steps}`; }

// The stances give no VRPs: the planner places each where the stance's static margin is
// largest, the CoM Δz_vrp = 0.9 m above the soles (docs/scenario-format.md), and the robot
// starts at rest over the first one.

const HIP_Y = 0.113;     // m, feet under the hips

let s = scenario("walk");
s.describe(`${steps} flat steps of ${length} m, hands free`);
s.robot("../scenarios/robots/toro.yaml");
s.seed(1);
s.planner(#{ improve_order: "longest_first" });
s.ground(0.0);

let at = #{ foot_r: vec3(0, -HIP_Y, 0), foot_l: vec3(0, HIP_Y, 0) };
let name = #{ foot_r: s.contact("foot_r_0", "foot_r", at.foot_r),
              foot_l: s.contact("foot_l_0", "foot_l", at.foot_l) };
s.stance([name.foot_r, name.foot_l]);

for k in 1..=steps {
    let limb = if k % 2 == 1 { "foot_r" } else { "foot_l" };
    let target = vec3(k * length, side_sign(limb) * HIP_Y, 0);
    let next = s.contact(`${limb}_${k}`, limb, target);
    s.step(name[limb], next);
    s.swing_lift(name[limb], next, lift);
    at[limb] = target;
    name[limb] = next;
}
s
