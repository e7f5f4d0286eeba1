//! The analytic limb Jacobian (linear velocity of the end-effector point, angular velocity, world
//! axes) equals central finite differences (h = 1e-6) of the plant's link kinematics
//! (`limb_link_frames`, position and orientation log(R(q+h) R(q−h)ᵀ)/2h) within 1e-6 for every
//! limb and joint at random configurations and a tilted base; and the generalized gravity force
//! equals the finite-difference gradient of the limb's potential energy within 1e-6 N·m.

use mcdcm_control::LimbKinematics;
use mcdcm_plant::{JOINTS_PER_LIMB, PlantConfig, limb_link_frames};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// SplitMix64 in [−1, 1).
fn rand(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0
}

fn potential(config: &PlantConfig, l: usize, q: [f64; 6], base: &Isometry3<f64>) -> f64 {
    let limb = &config.limbs[l];
    let frames = limb_link_frames(limb, q);
    frames
        .iter()
        .zip(&limb.links)
        .map(|(f, link)| link.mass * config.gravity * (base * f * Point3::from(link.com)).z)
        .sum()
}

#[test]
fn jacobian_and_gravity_match_finite_differences() {
    let config = PlantConfig::toro();
    let mut seed = 7u64;
    let h = 1e-6;
    let mut worst_j: f64 = 0.0;
    let mut worst_g: f64 = 0.0;
    for trial in 0..20 {
        let base = Isometry3::from_parts(
            Translation3::new(
                rand(&mut seed),
                rand(&mut seed),
                0.9 + 0.1 * rand(&mut seed),
            ),
            UnitQuaternion::from_scaled_axis(Vector3::new(
                0.3 * rand(&mut seed),
                0.3 * rand(&mut seed),
                0.3 * rand(&mut seed),
            )),
        );
        for l in 0..4 {
            let limb = &config.limbs[l];
            let mut q = [0.0; JOINTS_PER_LIMB];
            for (k, v) in q.iter_mut().enumerate() {
                *v = if k == 2 {
                    0.6 + 0.2 * rand(&mut seed)
                } else {
                    0.8 * rand(&mut seed)
                };
            }
            let kin = LimbKinematics::new(limb, q, &base, config.gravity);
            for j in 0..JOINTS_PER_LIMB {
                let (mut qp, mut qm) = (q, q);
                qp[j] += h;
                qm[j] -= h;
                let ep = base * limb_link_frames(limb, qp)[5];
                let em = base * limb_link_frames(limb, qm)[5];
                let v = (ep.translation.vector - em.translation.vector) / (2.0 * h);
                let w = (ep.rotation * em.rotation.inverse()).scaled_axis() / (2.0 * h);
                let col = kin.jacobian.column(j);
                let err_v = (col.fixed_rows::<3>(0) - v).amax();
                let err_w = (col.fixed_rows::<3>(3) - w).amax();
                worst_j = worst_j.max(err_v).max(err_w);
                assert!(
                    err_v < 1e-6 && err_w < 1e-6,
                    "trial {trial} limb {l} joint {j}: linear error {err_v:e}, angular {err_w:e}"
                );
                // Q_g = −∂V/∂q.
                let dv = (potential(&config, l, qp, &base) - potential(&config, l, qm, &base))
                    / (2.0 * h);
                let err_g = (kin.gravity[j] + dv).abs();
                worst_g = worst_g.max(err_g);
                assert!(
                    err_g < 1e-6,
                    "trial {trial} limb {l} joint {j}: gravity force error {err_g:e}"
                );
            }
            let ee = kin.end_effector();
            let fk = base * limb_link_frames(limb, q)[5];
            assert!((ee.translation.vector - fk.translation.vector).norm() < 1e-12);
        }
    }
    eprintln!("worst Jacobian error {worst_j:e}, worst gravity-force error {worst_g:e}");
}
