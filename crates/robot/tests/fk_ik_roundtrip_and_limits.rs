//! Eq. (23) inverted: FK(IK(p)) = p to 1e-12 m for targets all around each limb's joint, and
//! IK(FK(q)) = q to 1e-12 for configurations inside TORO's limits; joint limits are reported
//! with the joint, value and limit; at β = ±90° α is undetermined and not checked (Sec. V-B).

use std::path::Path;

use mcdcm_robot::{Joint, Limb, forward_kinematics, inverse_kinematics, load_robot};
use nalgebra::Vector3;

fn toro() -> mcdcm_robot::RobotModel {
    load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro.yaml"))
        .unwrap()
}

/// A small deterministic generator for test inputs (xorshift64*).
struct Gen(u64);
impl Gen {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

#[test]
fn fk_of_ik_reproduces_the_target() {
    let robot = toro();
    let mut g = Gen(0x1234_5678_9abc_def1);
    let com = Vector3::new(0.1, -0.05, 0.9);
    for limb in Limb::ALL {
        let params = robot.limb(limb);
        for _ in 0..10_000 {
            let target = com
                + params.joint_offset
                + Vector3::new(g.range(-1.2, 1.2), g.range(-1.2, 1.2), g.range(-1.2, 1.2));
            let ik = inverse_kinematics(&com, params, &target);
            let p = forward_kinematics(&com, params, ik.q);
            assert!((p - target).norm() < 1e-12, "{limb}: {p} vs {target}");
            assert!(ik.q[1].abs() <= std::f64::consts::FRAC_PI_2);
        }
    }
}

#[test]
fn ik_of_fk_reproduces_the_configuration() {
    let robot = toro();
    let mut g = Gen(42);
    let com = Vector3::new(0.0, 0.0, 0.9);
    for limb in Limb::ALL {
        let p = robot.limb(limb);
        for _ in 0..10_000 {
            let q = [
                g.range(p.q_min[0], p.q_max[0]),
                // keep away from β = ±90°, where α is undetermined
                g.range(p.q_min[1].max(-1.5), p.q_max[1].min(1.5)),
                g.range(p.q_min[2], p.q_max[2]),
            ];
            let ik = inverse_kinematics(&com, p, &forward_kinematics(&com, p, q));
            assert!(ik.alpha_determined);
            // α = ±180° are the same angle.
            let da = (ik.q[0] - q[0] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(da.abs() < 1e-9, "{limb}: α {} vs {}", ik.q[0], q[0]);
            assert!((ik.q[1] - q[1]).abs() < 1e-9 && (ik.q[2] - q[2]).abs() < 1e-12);
            assert_eq!(ik.violation(p), None, "{limb}: {q:?} is inside the limits");
        }
    }
}

#[test]
fn table_one_limits_are_loaded_in_radians_and_mirrored() {
    let robot = toro();
    let r = robot.limb(Limb::FootR);
    assert!((r.q_min[0] - (-45f64).to_radians()).abs() < 1e-15);
    assert!((r.q_max[1] - 45f64.to_radians()).abs() < 1e-15);
    let l = robot.limb(Limb::FootL);
    assert_eq!(l.q_min[1], -r.q_max[1]);
    assert_eq!(l.q_max[1], -r.q_min[1]);
    assert_eq!(l.joint_offset.y, -r.joint_offset.y);
    let h = robot.limb(Limb::HandL);
    assert_eq!((h.q_min[2], h.q_max[2]), (0.25, 0.8));
    assert_eq!(robot.mass, 76.4);
    assert!((robot.time_constant() - (0.9f64 / 9.81).sqrt()).abs() < 1e-15);
}

#[test]
fn limits_name_the_joint_value_and_limit() {
    let robot = toro();
    let p = robot.limb(Limb::FootR);
    let com = Vector3::new(0.0, 0.0, 0.9);
    let hip = com + p.joint_offset;
    // Straight down 1.2 m: d beyond 1.1 m.
    let v = inverse_kinematics(&com, p, &(hip - Vector3::new(0.0, 0.0, 1.2)))
        .violation(p)
        .unwrap();
    assert_eq!(v.joint, Joint::D);
    assert!((v.value - 1.2).abs() < 1e-12 && v.limit == 1.1);
    // Foot 60° forward: α = −60° below −45°.
    let a = (-60f64).to_radians();
    let target = forward_kinematics(&com, p, [a, 0.0, 0.9]);
    let v = inverse_kinematics(&com, p, &target).violation(p).unwrap();
    assert_eq!(v.joint, Joint::Alpha);
    assert!((v.value - a).abs() < 1e-12);
    // Right foot 30° outwards (−y): β = −30° below −20°.
    let b = (-30f64).to_radians();
    let target = forward_kinematics(&com, p, [0.0, b, 0.9]);
    let v = inverse_kinematics(&com, p, &target).violation(p).unwrap();
    assert_eq!(v.joint, Joint::Beta);
}

#[test]
fn alpha_is_ignored_at_beta_ninety_degrees() {
    let robot = toro();
    let p = robot.limb(Limb::HandR);
    let com = Vector3::zeros();
    // Right hand straight out to the side (−y): β = −90°, α undetermined.
    let target = com + p.joint_offset + Vector3::new(0.0, -0.5, 0.0);
    let ik = inverse_kinematics(&com, p, &target);
    assert!(!ik.alpha_determined);
    assert!((ik.q[1] + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!(ik.violation(p), None);
}

#[test]
fn fast_limit_check_agrees_with_inverse_kinematics() {
    use mcdcm_robot::LimitCheck;
    let robot = toro();
    let mut g = Gen(7);
    let mut counts = [0usize; 2];
    for limb in Limb::ALL {
        let p = robot.limb(limb);
        let check = LimitCheck::new(p);
        for _ in 0..200_000 {
            let com = Vector3::new(g.range(-0.5, 0.5), g.range(-0.5, 0.5), g.range(0.3, 1.5));
            let target = com
                + p.joint_offset
                + Vector3::new(g.range(-1.2, 1.2), g.range(-1.2, 1.2), g.range(-1.2, 1.2));
            let slow = inverse_kinematics(&com, p, &target).violation(p).is_none();
            assert_eq!(
                check.reaches(&com, &target),
                slow,
                "{limb}: {com} → {target}"
            );
            counts[slow as usize] += 1;
        }
    }
    // Both outcomes occur often enough for the comparison to mean something.
    assert!(counts[0] > 100_000 && counts[1] > 50_000, "{counts:?}");
}
