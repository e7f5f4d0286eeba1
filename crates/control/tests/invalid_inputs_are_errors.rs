//! Invalid controller inputs are `ControlError`s naming the offending value: a limb index ≥ 4, a
//! limb given twice, an empty stance, a non-positive K_ξ or negative contact damping.

mod common;

use mcdcm_control::{BalanceController, BalanceGains, ControlError};

#[test]
fn invalid_stances_and_gains_are_rejected() {
    let (config, _plant, mut c) = common::setup(BalanceGains::default());
    let limits = common::double_support_limits()[0].1;
    assert_eq!(
        c.set_stance(&[(4, limits)]),
        Err(ControlError::NoSuchLimb { limb: 4, limbs: 4 })
    );
    assert_eq!(
        c.set_stance(&[(1, limits), (1, limits)]),
        Err(ControlError::DuplicateLimb { limb: 1 })
    );
    assert_eq!(c.set_stance(&[]), Err(ControlError::EmptyStance));
    let err = BalanceController::new(&config, BalanceGains::with_k_xi(0.0)).unwrap_err();
    assert_eq!(
        err,
        ControlError::InvalidGain {
            name: "k_xi",
            value: 0.0
        }
    );
    let gains = BalanceGains {
        d_contact_linear: -1.0,
        ..BalanceGains::default()
    };
    assert_eq!(
        BalanceController::new(&config, gains).unwrap_err(),
        ControlError::InvalidGain {
            name: "d_contact_linear",
            value: -1.0
        }
    );
}

#[test]
fn invalid_limb_tasks_and_joint_limits_are_rejected_and_change_nothing() {
    use mcdcm_control::{LimbTask, PoseReference};
    use nalgebra::{UnitQuaternion, Vector3};
    let (_config, _plant, mut c) = common::setup(BalanceGains::default());
    let before = *c.limb_task(2);
    let limits = common::double_support_limits()[0].1;
    assert_eq!(
        c.set_limb_task(4, LimbTask::Posture),
        Err(ControlError::NoSuchLimb { limb: 4, limbs: 4 })
    );
    assert_eq!(
        c.set_limb_task(
            2,
            LimbTask::Contact {
                limits,
                scale: f64::NAN
            }
        ),
        Err(ControlError::NonFiniteReference {
            what: "contact scale"
        })
    );
    let reference = PoseReference {
        position: Vector3::new(0.3, f64::INFINITY, 1.0),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
        orientation: UnitQuaternion::identity(),
    };
    assert_eq!(
        c.set_limb_task(2, LimbTask::Track(reference)),
        Err(ControlError::NonFiniteReference {
            what: "pose reference"
        })
    );
    assert_eq!(*c.limb_task(2), before, "a rejected task changes nothing");
    // A ramp factor outside [0, 1] is clamped.
    c.set_limb_task(2, LimbTask::Contact { limits, scale: 3.0 })
        .unwrap();
    assert!(matches!(c.limb_task(2), LimbTask::Contact { scale, .. } if *scale == 1.0));
    let mut lower = [f64::NEG_INFINITY; 24];
    let upper = [f64::INFINITY; 24];
    lower[7] = 1.0;
    lower[8] = 2.0;
    let mut upper2 = upper;
    upper2[8] = 1.5;
    assert_eq!(
        c.set_joint_limits(&lower, &upper2),
        Err(ControlError::InvalidJointLimits {
            joint: 8,
            lower: 2.0,
            upper: 1.5
        })
    );
    assert_eq!(
        c.model().q_min[7],
        f64::NEG_INFINITY,
        "rejected limits change nothing"
    );
    lower[0] = f64::NAN;
    assert!(c.set_joint_limits(&lower, &upper).is_err());
}
