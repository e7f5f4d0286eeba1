//! The swing's velocity and acceleration (derivatives of the quintic pieces of eq. (22)) agree
//! with central finite differences of its position and velocity inside every piece, and are
//! zero at the piece boundaries (each piece starts and ends at rest).

use mcdcm_planner::swing::Swing;
use nalgebra::Vector3;

#[test]
fn swing_derivatives_are_consistent() {
    let points = vec![
        Vector3::new(0.0, -0.113, 0.0),
        Vector3::new(0.12, -0.113, 0.20),
        Vector3::new(0.43, -0.113, 0.20),
        Vector3::new(0.55, -0.113, 0.0),
    ];
    let swing = Swing::new(points, 1.0, 4.0, &Vector3::repeat(0.5));
    let h = 1e-5;
    let mut worst_v: f64 = 0.0;
    let mut worst_a: f64 = 0.0;
    for i in 1..3000 {
        let t = 1.0 + 3.0 * i as f64 / 3000.0;
        let fd_v = (swing.position(t + h) - swing.position(t - h)) / (2.0 * h);
        let fd_a = (swing.velocity(t + h) - swing.velocity(t - h)) / (2.0 * h);
        worst_v = worst_v.max((fd_v - swing.velocity(t)).norm());
        worst_a = worst_a.max((fd_a - swing.acceleration(t)).norm());
    }
    assert!(worst_v < 1e-8, "velocity vs FD: {worst_v}");
    assert!(worst_a < 1e-6, "acceleration vs FD: {worst_a}");
    let mut t = swing.t_start;
    for &d in &swing.piece_durations {
        assert!(swing.velocity(t).norm() < 1e-12);
        assert!(swing.acceleration(t).norm() < 1e-12);
        t += d;
        assert!(swing.velocity(t - 1e-12).norm() < 1e-9);
        assert!(swing.acceleration(t - 1e-12).norm() < 1e-6);
    }
    assert_eq!(swing.acceleration(0.5), Vector3::zeros());
    assert_eq!(swing.acceleration(5.0), Vector3::zeros());
}
