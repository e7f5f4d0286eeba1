//! The yardstick of a plan's duration: the shortest plan known for a scenario, and the proven
//! lower bound ([`crate::bound`]).
//!
//! `data/best_known.json` records, for the shipped scenarios, the shortest feasible plan a
//! reference run found (`mcdcm plan FILE --starts 200`, far more starts than the default),
//! with its durations, so that anyone can check it again. An entry belongs to one problem: its
//! fingerprint hashes everything that decides feasibility (robot, stances, VRPs, x_0, ξ_{d,T},
//! environment, swing via points, Δt, T_min, w_div,max, Q, the margin) and nothing that only
//! steers the search (seed, starts, candidates, Algorithm 2's order and mode). A scenario
//! edited in any of those ways has no best known plan until one is recorded.

use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

/// The table shipped with the crate.
const TABLE: &str = include_str!("../data/best_known.json");

/// One scenario's best known plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BestKnown {
    /// Scenario name.
    pub scenario: String,
    /// The file it was planned from, relative to the repository.
    pub file: String,
    /// [`fingerprint`] of the problem.
    pub fingerprint: String,
    /// Total duration (s).
    pub total: f64,
    /// Its segment durations (s).
    pub durations: Vec<f64>,
    /// The command that found it.
    pub found_by: String,
}

/// The file's layout.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    format: String,
    entries: Vec<BestKnown>,
}

/// Every entry of the shipped table.
pub fn table() -> Vec<BestKnown> {
    let t: Table = serde_json::from_str(TABLE).expect("data/best_known.json is valid (tested)");
    debug_assert_eq!(t.format, "mcdcm-best-known");
    t.entries
}

/// The best known plan of `scenario`'s problem, when one is recorded.
pub fn best_known(scenario: &Scenario) -> Option<BestKnown> {
    let f = fingerprint(scenario);
    table().into_iter().find(|e| e.fingerprint == f)
}

/// A 64-bit FNV-1a hash, as 16 hex digits, of everything in `scenario` that decides which
/// durations are feasible (see the module docs). Floating-point numbers enter by their exact
/// decimal form (Rust's shortest round-trip `Debug`).
pub fn fingerprint(scenario: &Scenario) -> String {
    let p = &scenario.params;
    let text = format!(
        "{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
        scenario.robot,
        scenario.stances,
        scenario.vrps,
        scenario.x0,
        scenario.xi_end,
        scenario.environment,
        scenario.swings,
        scenario.fixed_durations,
        p.dt,
        p.t_min,
        p.w_div_max,
        p.q_diag,
        p.margin,
    );
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}
