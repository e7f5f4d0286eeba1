//! The plan an instance follows: the scenario, its segment durations and transition times, and
//! what the control tick needs from them, built once at initialization and then read only.

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, Scenario, plan, stance_wrench_contacts};
use mcdcm_robot::{LIMB_COUNT, Limb};
use mcdcm_sim::ExecutionPlan;
use mcdcm_wrench::WrenchContact;

/// What identifies a plan: the effective inputs it was made from (the `scenario` parameter as
/// given, the `seed` parameter as set, the `scriptParams`) and the seed the search used. A plan
/// is reused only for the same `scenario`, `seed` and `scriptParams` (`seed` −1 and an explicit
/// seed are different inputs, even when the explicit one is the scenario's own).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanKey {
    /// The `scenario` parameter.
    pub scenario: String,
    /// The seed the search used.
    pub seed: u64,
    /// The `seed` parameter it was planned with (−1: the scenario's).
    pub requested_seed: i32,
    /// The `scriptParams` parameter it was planned with.
    pub script_params: String,
    /// The `margin` parameter it was planned with (m; −1: the scenario's `planner.margin`).
    pub requested_margin: f64,
}

impl PlanKey {
    /// Whether a plan made from this key is the plan of these parameters.
    pub fn made_from(&self, scenario: &str, seed: i32, script_params: &str, margin: f64) -> bool {
        self.scenario == scenario
            && self.requested_seed == seed
            && self.script_params == script_params
            && self.requested_margin.to_bits() == margin.to_bits()
    }
}

/// Parses the `scriptParams` parameter: `name=value` entries separated by `;` (empty entries
/// and surrounding spaces ignored), each as `mcdcm plan --param name=value`
/// ([`mcdcm_script::parse_param_list`]). A malformed entry or a name given twice is the error
/// message.
pub fn parse_script_params(text: &str) -> Result<mcdcm_script::Params, String> {
    mcdcm_script::parse_param_list(text)
}

/// A built plan: the executable plan of `mcdcm-sim` (scenario, durations, transitions,
/// reference trajectory, timeline; its fields read through `Deref`) and what the external-plant
/// tick needs besides.
pub struct PlanData {
    /// What it was planned from.
    pub key: PlanKey,
    /// The plan, its seed set to `key.seed`.
    pub exec: ExecutionPlan,
    /// Contacts of each stance with their limits, for the wrench QP.
    pub stance_contacts: Vec<Vec<WrenchContact>>,
    /// Limb of each of those contacts.
    pub stance_limbs: Vec<Vec<Limb>>,
    /// Which limbs are in contact in each stance.
    pub stance_active: Vec<[bool; LIMB_COUNT]>,
}

impl std::ops::Deref for PlanData {
    type Target = ExecutionPlan;

    fn deref(&self) -> &ExecutionPlan {
        &self.exec
    }
}

/// The scenario file the `scenario` parameter names.
pub fn scenario_path(param: &str, resources: Option<&Path>) -> Result<PathBuf, String> {
    mcdcm_fmi2::resource::resource_path("scenario", param, resources)
}

/// A scenario YAML, a YAML naming a `script:`, or a Rhai script (`.rhai`), as the CLI reads
/// them (`mcdcm_script::load_any`), with the script parameters of `scriptParams`.
fn load_scenario_or_script(path: &Path, script_params: &str) -> Result<Scenario, String> {
    let params = parse_script_params(script_params)?;
    mcdcm_script::load_any(path, &params).map_err(|e| format!("scenario error: {e}"))
}

impl PlanData {
    /// Loads the scenario (with the script parameters `script_params`, `name=value;...`) and
    /// runs the planner (search and Algorithm 2). `seed` < 0 takes the scenario's. Returns the
    /// plan and the planner's log line, or the error for the log.
    pub fn plan(
        param: &str,
        resources: Option<&Path>,
        seed: i32,
        script_params: &str,
        margin: f64,
    ) -> Result<(PlanData, String), String> {
        let path = scenario_path(param, resources)?;
        let mut scenario = load_scenario_or_script(&path, script_params)?;
        if margin != -1.0 {
            scenario.params.margin = margin;
        }
        let options = PlanOptions {
            seed: (seed >= 0).then_some(seed as u64),
            ..PlanOptions::default()
        };
        let outcome = plan(&scenario, &options, &mut |_| {});
        if !outcome.feasible {
            let why = outcome
                .failure
                .map(|f| f.to_string())
                .unwrap_or_else(|| "no failure recorded".into());
            return Err(format!(
                "scenario '{}' ({}) is infeasible: {why} (planned in {:.3} s)",
                scenario.name,
                path.display(),
                outcome.wall_s
            ));
        }
        let line = format!(
            "planned scenario '{}' ({}), seed {}: total {:.4} s over {} stances, {} QPs, in {:.3} s \
             ({} starts on {} threads; the kept one: search {:.3} s + Algorithm 2 {:.3} s)",
            scenario.name,
            path.display(),
            outcome.seed,
            outcome.total,
            scenario.stance_count(),
            outcome.qp_count,
            outcome.wall_s,
            outcome.starts.len(),
            outcome.threads,
            outcome.initial_s,
            outcome.improve_s
        );
        let key = PlanKey {
            scenario: param.to_string(),
            seed: outcome.seed,
            requested_seed: seed.max(-1),
            script_params: script_params.to_string(),
            requested_margin: margin,
        };
        let data = PlanData::build(
            key,
            scenario,
            outcome.durations,
            outcome.transitions,
            outcome.total,
        )?;
        Ok((data, line))
    }

    /// Rebuilds a plan from its durations and transitions (a deserialized FMU state).
    pub fn rebuild(
        key: PlanKey,
        resources: Option<&Path>,
        durations: Vec<f64>,
        transitions: Vec<f64>,
        total: f64,
    ) -> Result<PlanData, String> {
        let path = scenario_path(&key.scenario, resources)?;
        let mut scenario = load_scenario_or_script(&path, &key.script_params)?;
        if key.requested_margin != -1.0 {
            scenario.params.margin = key.requested_margin;
        }
        if durations.len() != scenario.segment_count()
            || transitions.len() + 1 != scenario.stance_count()
        {
            return Err(format!(
                "the saved plan has {} durations and {} transitions, scenario '{}' needs {} and {}",
                durations.len(),
                transitions.len(),
                scenario.name,
                scenario.segment_count(),
                scenario.stance_count() - 1
            ));
        }
        PlanData::build(key, scenario, durations, transitions, total)
    }

    fn build(
        key: PlanKey,
        scenario: Scenario,
        durations: Vec<f64>,
        transitions: Vec<f64>,
        total: f64,
    ) -> Result<PlanData, String> {
        let mut exec = ExecutionPlan::new(scenario, durations, transitions, total)
            .map_err(|e| e.to_string())?;
        exec.seed = key.seed;
        let scenario = &exec.scenario;
        let stance_contacts = stance_wrench_contacts(scenario);
        let stance_limbs = scenario
            .stances
            .iter()
            .map(|s| s.contacts.iter().map(|c| c.limb).collect())
            .collect();
        let stance_active = scenario
            .stances
            .iter()
            .map(|s| {
                let mut active = [false; LIMB_COUNT];
                for c in &s.contacts {
                    active[c.limb.index()] = true;
                }
                active
            })
            .collect();
        Ok(PlanData {
            key,
            exec,
            stance_contacts,
            stance_limbs,
            stance_active,
        })
    }
}
