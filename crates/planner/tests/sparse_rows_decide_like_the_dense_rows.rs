//! The certificates' sparse contact rows accept exactly the wrenches the dense rows of
//! `contact_constraints` accept (to the same tolerance), on random wrenches around the limits
//! of every limb of TORO, many of them on or near a bound.

mod common;

use mcdcm_planner::certificate::{CERTIFICATE_ROW_TOLERANCE, SparseRows};
use mcdcm_planner::rng::SplitMix64;
use mcdcm_wrench::contact_constraints;
use nalgebra::Vector6;

#[test]
fn sparse_rows_accept_what_the_dense_rows_accept() {
    let s = common::shipped("wall_lean.yaml");
    let mut rng = SplitMix64::new(3);
    let (mut yes, mut no) = (0, 0);
    for contacts in mcdcm_planner::stance_wrench_contacts(&s) {
        for c in contacts {
            let l = c.limits;
            let sparse = SparseRows::new(&l);
            let (a, b) = contact_constraints(&l);
            for _ in 0..20_000 {
                let fz = rng.range(0.5 * l.fz_min, 1.1 * l.fz_max);
                let mut w = Vector6::new(
                    rng.range(-0.5, 0.5) * fz,
                    rng.range(-0.5, 0.5) * fz,
                    fz,
                    rng.range(-0.05, 0.05) * fz,
                    rng.range(-0.12, 0.06) * fz,
                    rng.range(-1.2, 1.2) * l.tau_z_max,
                );
                // Put one entry exactly on a bound now and then.
                if rng.range(0.0, 1.0) < 0.3 {
                    w[0] = l.mu * w[2];
                }
                let dense = a.iter().zip(&b).all(|(row, &bound)| {
                    let lhs: f64 = (0..6).map(|i| row[i] * w[i]).sum();
                    lhs <= bound + CERTIFICATE_ROW_TOLERANCE
                });
                assert_eq!(sparse.hold(&w), dense, "{w:?}");
                if dense {
                    yes += 1;
                } else {
                    no += 1;
                }
            }
        }
    }
    assert!(yes > 1000 && no > 1000, "{yes} accepted, {no} refused");
}
