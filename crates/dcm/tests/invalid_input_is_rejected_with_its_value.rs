//! Every `DcmError` variant is produced by the matching bad input and carries the offending value
//! and segment index; a VRP gap up to 1e-12 m is accepted, a larger one is not; a failed rebuild
//! leaves the trajectory unchanged.

mod common;

use common::b_paper;
use mcdcm_dcm::{DcmController, DcmError, Segment, SegmentSpec, Trajectory, Vector3};

fn good_plan() -> Vec<SegmentSpec> {
    let a = Vector3::new(0.0, 0.0, 0.9);
    let c = Vector3::new(0.3, 0.1, 0.9);
    vec![
        SegmentSpec::fixed(1.0, a),
        SegmentSpec::transition(0.8, a, c),
        SegmentSpec::fixed(1.0, c),
        SegmentSpec::transition(0.5, c, a),
    ]
}

fn build(b: f64, x0: Vector3<f64>, xi_end: Vector3<f64>, plan: &[SegmentSpec]) -> DcmError {
    let err = Trajectory::new(b, x0, xi_end, plan).expect_err("input must be rejected");
    assert!(!err.to_string().is_empty());
    err
}

#[test]
fn each_variant_from_its_bad_input() {
    let b = b_paper();
    let (x0, xi) = (Vector3::new(0.0, 0.0, 0.9), Vector3::new(0.0, 0.0, 0.9));
    let plan = good_plan();
    assert!(Trajectory::new(b, x0, xi, &plan).is_ok());

    assert_eq!(build(b, x0, xi, &[]), DcmError::NoSegments);

    for bad in [0.0, -1.0] {
        let mut p = plan.clone();
        p[2].duration = bad;
        assert_eq!(
            build(b, x0, xi, &p),
            DcmError::NonPositiveDuration {
                index: 2,
                value: bad
            }
        );
    }

    for bad_b in [0.0, -0.3] {
        assert_eq!(
            build(bad_b, x0, xi, &plan),
            DcmError::NonPositiveTimeConstant { b: bad_b }
        );
    }

    let nan = f64::NAN;
    let nf = |what, index| DcmError::NonFinite { what, index };
    assert_eq!(build(nan, x0, xi, &plan), nf("b", None));
    assert_eq!(build(f64::INFINITY, x0, xi, &plan), nf("b", None));
    assert_eq!(
        build(b, Vector3::new(0.0, nan, 0.0), xi, &plan),
        nf("x0", None)
    );
    assert_eq!(
        build(b, x0, Vector3::new(f64::INFINITY, 0.0, 0.0), &plan),
        nf("xi_end", None)
    );
    let mut p = plan.clone();
    p[1].duration = nan;
    assert_eq!(build(b, x0, xi, &p), nf("duration", Some(1)));
    let mut p = plan.clone();
    p[3].vrp_end.z = f64::NEG_INFINITY;
    assert_eq!(build(b, x0, xi, &p), nf("vrp_end", Some(3)));
    let mut p = plan.clone();
    p[0].vrp_start.x = nan;
    assert_eq!(build(b, x0, xi, &p), nf("vrp_start", Some(0)));
    // Coefficients overflow: b_T = b/T = 1e300/1e-10 is infinite.
    let p = [SegmentSpec::transition(
        1e-10,
        x0,
        x0 + Vector3::new(0.1, 0.0, 0.0),
    )];
    assert_eq!(
        build(1e300, x0, xi, &p),
        nf("segment coefficients", Some(0))
    );
    // Total duration overflows.
    let p = [
        SegmentSpec::fixed(1.7e308, x0),
        SegmentSpec::fixed(1.7e308, x0),
    ];
    assert_eq!(build(b, x0, xi, &p), nf("total duration", None));

    let mut p = plan.clone();
    p[3].vrp_start += Vector3::new(0.0, 1e-3, 0.0);
    match build(b, x0, xi, &p) {
        DcmError::DiscontinuousVrp { index, gap } => {
            assert_eq!(index, 3);
            assert!((gap - 1e-3).abs() < 1e-12, "gap {gap}");
        }
        other => panic!("expected DiscontinuousVrp, got {other:?}"),
    }
    // Within the tolerance: accepted, and the segment starts exactly where the previous ends.
    let mut p = plan.clone();
    p[3].vrp_start += Vector3::new(0.0, 5e-13, 0.0);
    let t = Trajectory::new(b, x0, xi, &p).expect("gap below 1e-12 m is accepted");
    assert_eq!(t.segment(3).vrp_start(), t.segment(2).vrp_end());

    // Single segments validate the same way.
    assert_eq!(
        Segment::new(b, &SegmentSpec::fixed(-1.0, x0), xi, x0).unwrap_err(),
        DcmError::NonPositiveDuration {
            index: 0,
            value: -1.0
        }
    );
    assert_eq!(
        Segment::new(-b, &plan[0], xi, x0).unwrap_err(),
        DcmError::NonPositiveTimeConstant { b: -b }
    );
    assert_eq!(
        Segment::new(b, &plan[0], Vector3::repeat(nan), x0).unwrap_err(),
        nf("xi_end", None)
    );
}

#[test]
fn controller_rejects_bad_parameters() {
    let b = b_paper();
    let k = Vector3::new(0.3, 0.3, 0.3);
    assert!(DcmController::try_new(76.4, b, k).is_ok());
    for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        match DcmController::try_new(m, b, k).unwrap_err() {
            DcmError::NonPositiveMass { mass } => {
                assert!(mass == m || (mass.is_nan() && m.is_nan()))
            }
            other => panic!("expected NonPositiveMass, got {other:?}"),
        }
    }
    assert_eq!(
        DcmController::try_new(76.4, 0.0, k).unwrap_err(),
        DcmError::NonPositiveTimeConstant { b: 0.0 }
    );
    assert_eq!(
        DcmController::try_new(76.4, b, Vector3::new(0.3, -0.1, 0.3)).unwrap_err(),
        DcmError::InvalidGain {
            axis: 1,
            value: -0.1
        }
    );
    assert_eq!(
        DcmController::try_new(76.4, b, Vector3::new(0.3, 0.3, 0.0)).unwrap_err(),
        DcmError::InvalidGain {
            axis: 2,
            value: 0.0
        }
    );
}

#[test]
fn failed_rebuild_leaves_trajectory_unchanged() {
    let b = b_paper();
    let (x0, xi) = (Vector3::new(0.02, 0.0, 0.9), Vector3::new(0.0, 0.0, 0.9));
    let plan = good_plan();
    let mut traj = Trajectory::new(b, x0, xi, &plan).unwrap();
    let before: Vec<_> = (0..=33).map(|k| traj.eval(0.1 * k as f64)).collect();
    let duration = traj.duration();

    let mut bad = plan.clone();
    bad[2].duration = -0.5;
    assert!(traj.rebuild(x0, xi, &bad).is_err());
    // Passes validation, fails when the coefficients overflow (after the backward pass).
    let overflow = [
        SegmentSpec::fixed(1.0, x0),
        SegmentSpec::transition(1e-310, x0, x0 + Vector3::new(1e300, 0.0, 0.0)),
    ];
    assert!(traj.rebuild(x0, xi, &overflow).is_err());

    assert_eq!(traj.duration(), duration);
    assert_eq!(traj.segment_count(), plan.len());
    let after: Vec<_> = (0..=33).map(|k| traj.eval(0.1 * k as f64)).collect();
    assert_eq!(before, after);
}
