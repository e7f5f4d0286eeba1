//! `Trajectory::rebuild` on a trajectory that held another plan (longer or shorter) gives
//! bit-for-bit the same segments and evaluated states as `Trajectory::new` on the new plan.

mod common;

use common::{b_paper, plan_60s, plan_120s};
use mcdcm_dcm::{DcmState, Trajectory, Vector3};

fn bits(s: &DcmState) -> Vec<u64> {
    [
        s.vrp, s.vrp_vel, s.vrp_acc, s.dcm, s.dcm_vel, s.com, s.com_vel, s.com_acc,
    ]
    .iter()
    .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
    .collect()
}

fn assert_identical(a: &Trajectory, b: &Trajectory) {
    assert_eq!(a.segment_count(), b.segment_count());
    assert_eq!(a.duration().to_bits(), b.duration().to_bits());
    for i in 0..a.segment_count() {
        assert_eq!(a.segment(i), b.segment(i), "segment {i}");
        assert_eq!(
            a.segment_start_time(i).to_bits(),
            b.segment_start_time(i).to_bits()
        );
    }
    let n = 5000;
    for k in 0..=n {
        // Includes times past the end.
        let t = a.duration() * 1.05 * k as f64 / n as f64;
        assert_eq!(bits(&a.eval(t)), bits(&b.eval(t)), "t = {t}");
    }
}

#[test]
fn rebuild_equals_new_bit_for_bit() {
    let b = b_paper();
    let (short, long) = (plan_60s(), plan_120s());
    let fresh_short = Trajectory::new(b, short.x0, short.xi_end, &short.specs).unwrap();
    let fresh_long = Trajectory::new(b, long.x0, long.xi_end, &long.specs).unwrap();

    // Grow: short → long, then shrink: long → short, then a different start and target.
    let mut reused = Trajectory::new(b, short.x0, short.xi_end, &short.specs).unwrap();
    reused.rebuild(long.x0, long.xi_end, &long.specs).unwrap();
    assert_identical(&reused, &fresh_long);
    reused
        .rebuild(short.x0, short.xi_end, &short.specs)
        .unwrap();
    assert_identical(&reused, &fresh_short);

    let (x0, xi) = (short.x0 + Vector3::new(0.01, 0.0, 0.0), short.xi_end);
    reused.rebuild(x0, xi, &short.specs).unwrap();
    let fresh = Trajectory::new(b, x0, xi, &short.specs).unwrap();
    assert_identical(&reused, &fresh);
    assert_ne!(
        reused.segment(0).com_start(),
        fresh_short.segment(0).com_start()
    );
}
