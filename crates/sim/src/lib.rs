//! # The closed loop: a plan executed on the simulated TORO
//!
//! [`ExecutionPlan`] rebuilds a plan's reference trajectory (15-21) and limb timeline from its
//! durations; [`Schedule`] completes the timeline for a robot (approaches to first contacts,
//! retreats from last ones, force ramps at touch-down and lift-off); [`ClosedLoop`] runs, at
//! each t_k = k Δt (1 ms by default),
//!
//! 1. the measured state of the rapier plant (`mcdcm_plant`),
//! 2. each limb's task at t_k — support with its ramp factor, Cartesian impedance along p_d(t)
//!    oriented to the target surface, or a posture,
//! 3. the whole-body balance controller (`mcdcm_control`: DCM force (13)/(14) at x_d(t_k),
//!    ẋ_d, ẍ_d; torso PD; wrench QP; τ = −Σ J_kᵀ F_k − Q_g and the impedances),
//! 4. one plant step of Δt under τ,
//!
//! and records a [`Sample`] per tick and the [`Summary`] metrics. Steps 2 and 3 (with the
//! whole-body CoM computed from the measured base pose/twist and joint state by the
//! controller's own kinematics, and the fall detection) are [`PlanController`], the controller
//! half, which reads nothing from rapier: the FMU's `plant = joints` runs it alone on an
//! external simulator's measured state, and fed with the rapier plant's state it gives the
//! loop's torques bit for bit (`tests/controller_com_matches_the_plant.rs`). [`run`] does a whole run
//! and writes `summary.json` and `trajectory.csv`. [`Checkpoints`] keeps bounded copies of a loop
//! so that going back to an earlier tick costs the ticks since the nearest copy. Everything is deterministic: the same plan
//! and options give the same samples bit for bit.

mod calibration;
mod checkpoint;
mod closed_loop;
mod environment;
mod error;
mod initial;
mod metrics;
mod plan;
mod plan_controller;
mod push;
mod record;
mod retime;
mod run;
mod sample;
mod schedule;
mod tree_initial;
mod tree_loop;
mod tree_plan_controller;
mod tree_run;

pub use calibration::{Calibration, CalibrationOptions, CalibrationResult};
pub use checkpoint::Checkpoints;
pub use closed_loop::{ClosedLoop, DEFAULT_K_XI, SimOptions, plant_config};
pub use environment::plant_environment;
pub use error::SimError;
pub use initial::{initial_posture, place_robot};
pub use metrics::{EVENT_MATCH_WINDOW, Metrics, PushRecord, RetimingSummary, Summary};
pub use plan::ExecutionPlan;
pub use plan_controller::{ControllerMemory, PlanController};
pub use push::Push;
pub use record::{CsvRecorder, csv_columns, csv_columns_named};
pub use retime::{
    GATE_DIRECTIONS, Gate, HOLD_CAPACITY_FRACTION, LATE_FACTOR, MAX_EVENTS, RESTART_DISTANCE,
    RESUME_FRACTION, REWIND_RATE, RetimeEvent, RetimeKind, RetimeOptions, Retimed, Retimer, gates,
};
pub use run::{RunOutput, RunResult, run, run_with};
pub use sample::Sample;
pub use schedule::{
    LimbCommand, Phase, PhaseKind, PlannedEvent, Schedule, ScheduleOptions, ScheduledContact,
};
pub use tree_initial::tree_initial_posture;
pub use tree_loop::{CONTACT_BOX_THICKNESS, measure, standing_base, tree_plant};
pub use tree_plan_controller::{TreePlanController, TreePlanMemory};
pub use tree_run::{
    TreePlanLoop, TreeSampleSink, TreeTickAccount, run_tree, run_tree_with, tree_contact_damping,
    tree_gains,
};
