//! Contact wrench on an end effector, read from rapier's contact impulses.

use nalgebra::Vector3;
use rapier3d_f64::prelude::{ColliderHandle, ColliderSet, NarrowPhase};

use crate::convert::to_na;

/// The wrench the environment exerts on one end effector during the last step, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactWrench {
    /// Total contact force, normal and friction (N).
    pub force: Vector3<f64>,
    /// Torque about the end-effector point (the origin of its frame, on the contact face) (N·m).
    pub torque: Vector3<f64>,
    /// Sum of the normal force magnitudes of the contact points (N), ≥ 0.
    pub normal_force: f64,
    /// Number of solver contact points that carried an impulse.
    pub num_points: usize,
}

/// Sums the impulses of every contact pair of collider `ee` over the last step of length `dt`
/// and turns them into a wrench about `ee_point`.
///
/// rapier's convention: per point, `data.impulse` is the normal impulse applied to collider 1
/// along −n (n points from collider 1 to collider 2), and `data.warmstart_tangent_world` the
/// friction impulse on collider 1 from the last substep only, as a world vector. With one substep
/// per step (the default here) that is the whole step's friction; with `substeps` > 1 it is scaled
/// by `substeps`, exact only when friction is the same in every substep (measured at rest: the
/// unscaled readout fell as 1/substeps, the normal impulse is the whole step's).
pub(crate) fn contact_wrench(
    narrow_phase: &NarrowPhase,
    colliders: &ColliderSet,
    ee: ColliderHandle,
    ee_point: &Vector3<f64>,
    dt: f64,
    substeps: usize,
) -> ContactWrench {
    let mut out = ContactWrench::default();
    for pair in narrow_phase.contact_pairs_with(ee) {
        if !pair.has_any_active_contact() {
            continue;
        }
        // Impulses are reported on collider 1; flip them if the end effector is collider 2.
        let sign = if pair.collider1 == ee { 1.0 } else { -1.0 };
        let (Some(c1), Some(c2)) = (colliders.get(pair.collider1), colliders.get(pair.collider2))
        else {
            continue;
        };
        for manifold in pair.solver_manifolds() {
            let n = to_na(manifold.data.normal);
            for point in &manifold.points {
                let lambda = point.data.impulse;
                if lambda <= 0.0 {
                    continue;
                }
                let friction = substeps as f64 * to_na(point.data.warmstart_tangent_world);
                let impulse_on_1 = -lambda * n + friction;
                let f = sign * impulse_on_1 / dt;
                let p1 = to_na(c1.position().transform_point(point.local_p1));
                let p2 = to_na(c2.position().transform_point(point.local_p2));
                let p = 0.5 * (p1 + p2);
                out.force += f;
                out.torque += (p - ee_point).cross(&f);
                out.normal_force += lambda / dt;
                out.num_points += 1;
            }
        }
    }
    out
}
