//! The script type `PlanResult`: what `s.plan()` returns, for scripts that search.

use mcdcm_planner::PlanOutcome;
use rhai::{Array, Dynamic, Engine, FLOAT, INT};

use crate::geometry::Vec3;

/// The outcome of planning a scenario from a script.
#[derive(Debug, Clone)]
pub struct PlanResult {
    /// The planner's outcome.
    pub outcome: PlanOutcome,
    /// Every stance's VRP, given or placed (m).
    pub vrps: Vec<[f64; 3]>,
    /// Whether each VRP was placed by the planner.
    pub vrp_auto: Vec<bool>,
    /// The static margin of each VRP (m), `None` where the stance cannot hold the robot at
    /// rest there.
    pub static_margins: Vec<Option<f64>>,
}

fn floats(v: &[f64]) -> Array {
    v.iter().map(|&x| Dynamic::from_float(x)).collect()
}

fn summary(r: &PlanResult) -> String {
    match &r.outcome.failure {
        None => format!("feasible plan, total {:.3} s", r.outcome.total),
        Some(f) => format!("infeasible plan: {f}"),
    }
}

/// Registers `PlanResult` and its properties.
pub(crate) fn register(engine: &mut Engine) {
    engine.register_type_with_name::<PlanResult>("PlanResult");
    engine.register_get("feasible", |r: &mut PlanResult| r.outcome.feasible);
    engine.register_get("total", |r: &mut PlanResult| r.outcome.total as FLOAT);
    engine.register_get("durations", |r: &mut PlanResult| {
        floats(&r.outcome.durations)
    });
    engine.register_get("initial_durations", |r: &mut PlanResult| {
        floats(&r.outcome.initial_durations)
    });
    engine.register_get("transitions", |r: &mut PlanResult| {
        floats(&r.outcome.transitions)
    });
    engine.register_get("failure", |r: &mut PlanResult| {
        r.outcome.failure.map(|f| f.to_string()).unwrap_or_default()
    });
    engine.register_get("constraint", |r: &mut PlanResult| {
        r.outcome
            .failure
            .map(|f| f.constraint.kind().to_string())
            .unwrap_or_default()
    });
    engine.register_get("failure_time", |r: &mut PlanResult| {
        r.outcome
            .failure
            .map_or(Dynamic::UNIT, |f| Dynamic::from_float(f.time))
    });
    engine.register_get("failure_stance", |r: &mut PlanResult| {
        r.outcome
            .failure
            .map_or(Dynamic::UNIT, |f| Dynamic::from_int(f.stance as INT))
    });
    engine.register_get("failure_limb", |r: &mut PlanResult| {
        r.outcome
            .failure
            .and_then(|f| f.limb)
            .map(|l| l.name().to_string())
            .unwrap_or_default()
    });
    engine.register_get("planning_time", |r: &mut PlanResult| r.outcome.wall_s);
    engine.register_get("vrps", |r: &mut PlanResult| -> Array {
        r.vrps
            .iter()
            .map(|v| Dynamic::from(Vec3((*v).into())))
            .collect()
    });
    engine.register_get("vrp_auto", |r: &mut PlanResult| -> Array {
        r.vrp_auto.iter().map(|&b| Dynamic::from_bool(b)).collect()
    });
    engine.register_get("static_margins", |r: &mut PlanResult| -> Array {
        r.static_margins
            .iter()
            .map(|m| m.map_or(Dynamic::UNIT, Dynamic::from_float))
            .collect()
    });
    engine.register_fn("to_string", |r: &mut PlanResult| summary(r));
    engine.register_fn("to_debug", |r: &mut PlanResult| summary(r));
}
