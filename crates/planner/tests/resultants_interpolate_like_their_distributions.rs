//! What the interpolated blocks of the checker rest on: a resultant's divergence equals the
//! divergence summed over the contacts (`certificate_divergence`), and between two distributions
//! that satisfy a stance's rows every convex combination satisfies them too, with the combined
//! resultant (`Resultant::lerp`), on random distributions of every stance of both scenarios.

mod common;

use mcdcm_planner::certificate::{Resultant, SparseRows, certificate_divergence};
use mcdcm_planner::rng::SplitMix64;
use mcdcm_wrench::{MAX_CONTACTS, WrenchContact};
use nalgebra::{Vector3, Vector6};

/// A random distribution inside the rows of `contacts` (each component inside its range).
fn inside(contacts: &[WrenchContact], rng: &mut SplitMix64) -> [Vector6<f64>; MAX_CONTACTS] {
    let mut w = [Vector6::zeros(); MAX_CONTACTS];
    for (c, wk) in contacts.iter().zip(w.iter_mut()) {
        let l = c.limits;
        let fz = rng.range(l.fz_min, l.fz_max);
        *wk = Vector6::new(
            rng.range(-l.mu, l.mu) * fz,
            rng.range(-l.mu, l.mu) * fz,
            fz,
            rng.range(l.cop_min[1], l.cop_max[1]) * fz,
            rng.range(-l.cop_max[0], -l.cop_min[0]) * fz,
            rng.range(-l.tau_z_max, l.tau_z_max),
        );
    }
    w
}

#[test]
fn resultants_divide_like_the_contacts_and_interpolate_inside_the_rows() {
    let mut rng = SplitMix64::new(8);
    let mut n = 0;
    for file in ["step_over.yaml", "wall_lean.yaml"] {
        let s = common::shipped(file);
        for contacts in mcdcm_planner::stance_wrench_contacts(&s) {
            let rows: Vec<SparseRows> = contacts
                .iter()
                .map(|c| SparseRows::new(&c.limits))
                .collect();
            for _ in 0..500 {
                let com = s.x0 + Vector3::new(rng.range(-0.2, 0.3), rng.range(-0.1, 0.1), 0.0);
                let w_d = Vector6::from_fn(|_, _| rng.range(-50.0, 800.0));
                let a = inside(&contacts, &mut rng);
                let b = inside(&contacts, &mut rng);
                let (ra, rb) = (Resultant::of(&contacts, &a), Resultant::of(&contacts, &b));
                let d = ra.divergence(&com, &w_d);
                let reference = certificate_divergence(&contacts, &com, &a, &w_d);
                assert!((d - reference).amax() <= 1e-9, "{d:?} vs {reference:?}");
                let theta = rng.range(0.0, 1.0);
                let mut mix = [Vector6::zeros(); MAX_CONTACTS];
                for k in 0..contacts.len() {
                    mix[k] = a[k] * (1.0 - theta) + b[k] * theta;
                    assert!(rows[k].hold(&a[k]) && rows[k].hold(&b[k]));
                    assert!(
                        rows[k].hold(&mix[k]),
                        "a convex combination leaves the rows"
                    );
                }
                let r_mix = Resultant::of(&contacts, &mix);
                let lerp = ra.lerp(&rb, theta);
                assert!((r_mix.force - lerp.force).amax() <= 1e-9);
                assert!((r_mix.torque - lerp.torque).amax() <= 1e-9);
                n += 1;
            }
        }
    }
    assert!(n >= 5000, "{n}");
}
