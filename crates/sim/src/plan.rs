//! The plan a closed loop executes: the scenario, its segment durations and transition times,
//! and what follows from them — the reference trajectory (15-21) and the limbs' timeline.

use mcdcm_dcm::{SegmentSpec, Trajectory};
use mcdcm_planner::{PlanOutcome, Scenario, plan_segments, timeline::Timeline};

use crate::error::SimError;

/// A feasible plan, rebuilt from its durations.
#[derive(Debug, Clone)]
pub struct ExecutionPlan {
    /// The scenario.
    pub scenario: Scenario,
    /// Segment durations T_j (s).
    pub durations: Vec<f64>,
    /// Transition times t_{σi→σi+1} (s).
    pub transitions: Vec<f64>,
    /// Total duration (s).
    pub total: f64,
    /// The seed the planner's search used.
    pub seed: u64,
    /// The reference VRP, DCM and CoM (15-21); past `total` it rests at the last VRP.
    pub trajectory: Trajectory,
    /// End-effector references of the plan (Sec. V-B).
    pub timeline: Timeline,
}

impl ExecutionPlan {
    /// The plan of a planner outcome; an infeasible outcome is an error.
    pub fn from_outcome(scenario: Scenario, outcome: &PlanOutcome) -> Result<Self, SimError> {
        if !outcome.feasible {
            let why = outcome
                .failure
                .as_ref()
                .map_or_else(|| "no failure recorded".to_string(), |f| f.to_string());
            return Err(SimError::Plan(format!(
                "scenario '{}' has no feasible plan: {why}",
                scenario.name
            )));
        }
        let mut plan = Self::new(
            scenario,
            outcome.durations.clone(),
            outcome.transitions.clone(),
            outcome.total,
        )?;
        plan.seed = outcome.seed;
        Ok(plan)
    }

    /// The plan with segment durations `durations` and transition times `transitions`; its
    /// seed is the scenario's.
    pub fn new(
        scenario: Scenario,
        durations: Vec<f64>,
        transitions: Vec<f64>,
        total: f64,
    ) -> Result<Self, SimError> {
        if durations.len() != scenario.segment_count()
            || transitions.len() + 1 != scenario.stance_count()
        {
            return Err(SimError::Plan(format!(
                "{} durations and {} transitions given, scenario '{}' needs {} and {}",
                durations.len(),
                transitions.len(),
                scenario.name,
                scenario.segment_count(),
                scenario.stance_count() - 1
            )));
        }
        let mut segments: Vec<SegmentSpec> = Vec::new();
        plan_segments(&scenario, &durations, &mut segments)
            .map_err(|e| SimError::Plan(format!("trajectory: {e}")))?;
        let trajectory = Trajectory::new(
            scenario.robot.time_constant(),
            scenario.x0,
            scenario.xi_end,
            &segments,
        )
        .map_err(|e| SimError::Plan(format!("trajectory: {e}")))?;
        let timeline = Timeline::build(&scenario, &transitions, total);
        Ok(Self {
            seed: scenario.seed,
            scenario,
            durations,
            transitions,
            total,
            trajectory,
            timeline,
        })
    }

    /// Index of the stance active at `t`: the number of transitions at or before `t`.
    pub fn stance_at(&self, t: f64) -> usize {
        self.transitions.iter().take_while(|&&tr| t >= tr).count()
    }
}
