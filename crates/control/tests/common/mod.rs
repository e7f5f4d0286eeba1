//! Shared setup of the closed-loop tests: the TORO plant on flat ground, the balance controller
//! in double support with the planner's foot contact limits (scenarios/wall_lean.yaml, σ1).

use std::path::Path;

use mcdcm_control::{BalanceController, BalanceGains};
use mcdcm_planner::{load_scenario, stance_wrench_contacts};
use mcdcm_plant::{Environment, Plant, PlantConfig};
use mcdcm_wrench::ContactLimits;

/// The foot contact limits of the planner's first wall_lean stance (both feet), as
/// (limb index, limits).
pub fn double_support_limits() -> Vec<(usize, ContactLimits)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/wall_lean.yaml");
    let scenario = load_scenario(&path).expect("wall_lean scenario");
    let contacts = stance_wrench_contacts(&scenario);
    scenario.stances[0]
        .contacts
        .iter()
        .zip(&contacts[0])
        .map(|(c, w)| (c.limb.index(), w.limits))
        .collect()
}

/// The plant in its nominal posture and a controller with `gains` in double support.
#[allow(dead_code)] // the model-error tests build their own plant
pub fn setup(gains: BalanceGains) -> (PlantConfig, Plant, BalanceController) {
    let config = PlantConfig::toro();
    let plant = Plant::new(&config, &Environment::default()).expect("plant");
    let mut controller = BalanceController::new(&config, gains).expect("controller");
    controller
        .set_stance(&double_support_limits())
        .expect("stance");
    (config, plant, controller)
}
