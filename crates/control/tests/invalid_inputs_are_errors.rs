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
