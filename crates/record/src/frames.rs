//! The transform tree on `/tf`, as `foxglove.FrameTransforms`: `world → base` (the torso pose)
//! and, per limb, the chain of its six link frames (`limb_link_frames`) `base → limb/alpha →
//! limb/beta → limb/d → limb/gamma1 → limb/gamma2 → limb/gamma3`, each relative to its parent
//! as in the robot: a rotation about one axis, or the translation −d along z, so most
//! components are 0 and the messages stay short.

use mcdcm_plant::{JOINTS_PER_LIMB, NUM_LIMBS, PlantConfig, limb_link_frames};
use mcdcm_sim::Sample;

use crate::json;

/// The fixed frame: the simulation's world (z up, metres).
pub const WORLD_FRAME: &str = "world";
/// The torso (base) frame; its origin is the planning CoM in the nominal posture.
pub const BASE_FRAME: &str = "base";
/// Joint names of every limb, in joint order (as in `trajectory.csv`).
pub const JOINT_NAMES: [&str; JOINTS_PER_LIMB] =
    ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"];

/// Frame id of link `k` of `limb`: `"foot_r/alpha"` … `"hand_l/gamma3"`. The frame sits at the
/// joint that moves the link (links `d`, `gamma1..3` at the end effector).
pub fn link_frame_id(limb: &str, k: usize) -> String {
    format!("{limb}/{}", JOINT_NAMES[k])
}

/// The link frame ids of every limb, `[limb][k]`.
pub(crate) fn link_frame_ids(config: &PlantConfig) -> Vec<[String; JOINTS_PER_LIMB]> {
    config
        .limbs
        .iter()
        .map(|l| std::array::from_fn(|k| link_frame_id(&l.name, k)))
        .collect()
}

pub(crate) fn transform(
    out: &mut String,
    time: &str,
    parent: &str,
    child: &str,
    iso: &nalgebra::Isometry3<f64>,
    exact: bool,
) {
    out.push_str("{\"timestamp\":");
    out.push_str(time);
    out.push_str(",\"parent_frame_id\":");
    json::string(out, parent);
    out.push_str(",\"child_frame_id\":");
    json::string(out, child);
    out.push_str(",\"translation\":");
    if exact {
        json::vec3(out, &iso.translation.vector);
    } else {
        json::vec3_fixed(out, &iso.translation.vector);
    }
    out.push_str(",\"rotation\":");
    json::quat(out, &iso.rotation, exact);
    out.push('}');
}

/// Writes the `/tf` message of `s` at `time` (a Foxglove `time`): `world → base` in f64, the
/// 24 link frames relative to their parents to 10⁻⁶ m and 10⁻⁶ (quaternion components;
/// drawing only).
pub(crate) fn write_tf(
    out: &mut String,
    time: &str,
    s: &Sample,
    config: &PlantConfig,
    ids: &[[String; JOINTS_PER_LIMB]],
) {
    out.push_str("{\"transforms\":[");
    let base = nalgebra::Isometry3::from_parts(s.base_position.into(), s.torso);
    transform(out, time, WORLD_FRAME, BASE_FRAME, &base, true);
    for l in 0..NUM_LIMBS {
        let q: [f64; JOINTS_PER_LIMB] = std::array::from_fn(|k| s.q[JOINTS_PER_LIMB * l + k]);
        let frames = limb_link_frames(&config.limbs[l], q);
        for (k, frame) in frames.iter().enumerate() {
            out.push(',');
            if k == 0 {
                transform(out, time, BASE_FRAME, &ids[l][0], frame, false);
            } else {
                let local = frames[k - 1].inv_mul(frame);
                transform(out, time, &ids[l][k - 1], &ids[l][k], &local, false);
            }
        }
    }
    out.push_str("]}");
}
