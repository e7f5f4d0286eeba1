//! The CoP rectangle of a contact in the world frame.

use mcdcm_planner::plan_json::{ContactJson, LimbJson};

/// The four corners (m, world frame) of the CoP box `[cop_min, cop_max]` of `limb` in the
/// frame of `contact`: p + R (c_x, c_y, 0)ᵀ with R row-major, its first two columns spanning
/// the contact surface. Ordered around the rectangle (min-min, max-min, max-max, min-max).
pub fn contact_corners(contact: &ContactJson, limb: &LimbJson) -> [[f64; 3]; 4] {
    let (p, r) = (contact.position, contact.rotation);
    let (lo, hi) = (limb.cop_min, limb.cop_max);
    [
        (lo[0], lo[1]),
        (hi[0], lo[1]),
        (hi[0], hi[1]),
        (lo[0], hi[1]),
    ]
    .map(|(cx, cy)| [0, 1, 2].map(|i| p[i] + r[3 * i] * cx + r[3 * i + 1] * cy))
}
