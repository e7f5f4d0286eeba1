//! `WholeBodyCom`: the CoM velocity is the time derivative of the CoM along a motion of the base
//! and the joints (central differences, h = 1e-6 s, to 1e-8 m/s at 30 random states with base
//! speeds up to 1 m/s and 2 rad/s and joint rates up to 2 rad/s, 0.5 m/s), and in the nominal
//! posture at rest the CoM is the base origin (the planning CoM) to 1e-12 m.

use mcdcm_control::{MeasuredState, WholeBodyCom};
use mcdcm_plant::{NUM_JOINTS, PlantConfig};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// A small deterministic generator (SplitMix64) of values in [−1, 1].
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn vec(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next()) * scale
    }
}

fn moved(m: &MeasuredState, h: f64) -> MeasuredState {
    let mut out = *m;
    let rotation = UnitQuaternion::from_scaled_axis(m.base_angular_velocity * h) * m.base.rotation;
    out.base = Isometry3::from_parts(
        Translation3::from(m.base.translation.vector + m.base_linear_velocity * h),
        rotation,
    );
    for j in 0..NUM_JOINTS {
        out.q[j] = m.q[j] + m.q_dot[j] * h;
    }
    out
}

#[test]
fn the_com_velocity_is_the_derivative_of_the_com() {
    let config = PlantConfig::toro();
    let model = WholeBodyCom::new(&config);
    let nominal = config.nominal_posture();
    let (x, v) = model.com(&MeasuredState::at_rest(nominal.base, nominal.q));
    assert!(
        (x - nominal.base.translation.vector).norm() < 1e-12,
        "{x:?}"
    );
    assert!(v.norm() == 0.0);
    let mut rng = Rng(7);
    let mut worst = 0.0f64;
    for _ in 0..30 {
        let mut q = nominal.q;
        let mut q_dot = [0.0; NUM_JOINTS];
        for j in 0..NUM_JOINTS {
            q[j] += 0.3 * rng.next();
            q_dot[j] = if j % 6 == 2 { 0.5 } else { 2.0 } * rng.next();
        }
        let m = MeasuredState {
            base: Isometry3::from_parts(
                Translation3::from(rng.vec(1.0)),
                UnitQuaternion::from_scaled_axis(rng.vec(0.5)),
            ),
            base_linear_velocity: rng.vec(1.0),
            base_angular_velocity: rng.vec(2.0),
            q,
            q_dot,
        };
        let h = 1e-6;
        let (_, v) = model.com(&m);
        let fd = (model.com(&moved(&m, h)).0 - model.com(&moved(&m, -h)).0) / (2.0 * h);
        assert!(v.norm() > 0.1);
        worst = worst.max((v - fd).amax());
    }
    eprintln!("largest |xdot - central difference| {worst:.2e} m/s");
    assert!(worst < 1e-8, "{worst:e}");
}
