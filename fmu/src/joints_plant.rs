//! `plant = joints`: the FMU as the whole-body controller of an external plant. Each tick reads
//! the measured floating-base state (the `sensor.*` inputs: torso pose and twist, joint positions
//! and velocities) and outputs the joint torques `tau.*` of the controller half of the closed loop
//! ([`mcdcm_sim::PlanController`], the same code the built-in loop runs: schedule, force ramps,
//! impedance, wrench QP, force observer, fall detection and fallback), with every reference output.
//!
//! Tick k runs at plan time k Δt (Δt = `controlPeriod`) with the inputs set at the communication
//! point startTime + k Δt; fmi2DoStep(t, Δt) commits it and moves to tick k + 1. The controller
//! carries state from tick to tick (observer, QP warm start, fallback), so the tick of a
//! communication point is computed from the state committed by the previous doStep: setting
//! the inputs again at the same point recomputes it from there ([`JointsPlant::tick`]), and only
//! the inputs present at doStep enter the future. Allocation-free.

use std::sync::Arc;

use mcdcm_control::{BalanceGains, MeasuredState};
use mcdcm_plant::NUM_JOINTS;
use mcdcm_sim::{ControllerMemory, PlanController, Sample, SimOptions};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::controller::Outputs;
use crate::internal_plant::{fill_from_sample, fill_initial_posture, fill_retiming};
use crate::plan_data::PlanData;
use crate::variables::{INPUT_COUNT, input, variables};

/// Largest |‖q‖ − 1| accepted for `sensor.base.q` (−).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// The controller of one instance with `plant = joints` and what it was built from.
#[derive(Clone)]
pub struct JointsPlant {
    plan: Arc<PlanData>,
    k_xi: f64,
    dt: f64,
    control: PlanController,
    /// The controller's state after the last committed tick.
    committed: ControllerMemory,
    /// Ticks committed (the pending tick's index).
    ticks: u64,
    sample: Sample,
}

/// A saved [`JointsPlant`] state (an FMU state): its committed controller state and tick count.
#[derive(Clone)]
pub struct JointsState {
    committed: ControllerMemory,
    ticks: u64,
}

impl JointsPlant {
    /// The controller of `plan` with control period `dt` (s) and DCM gain `k_xi` (1/s), before
    /// tick 0.
    pub fn new(
        plan: Arc<PlanData>,
        k_xi: f64,
        dt: f64,
        calibrate: bool,
    ) -> Result<JointsPlant, String> {
        let options = SimOptions {
            dt,
            gains: BalanceGains::with_k_xi(k_xi),
            calibration: mcdcm_sim::CalibrationOptions::with_enabled(calibrate),
            ..SimOptions::default()
        };
        let control = PlanController::new(plan.exec.clone(), options)
            .map_err(|e| format!("plant = joints: {e}"))?;
        let committed = control.memory();
        Ok(JointsPlant {
            plan,
            k_xi,
            dt,
            control,
            committed,
            ticks: 0,
            sample: Sample::default(),
        })
    }

    /// Whether this controller belongs to `plan` with these parameters.
    pub fn fits(&self, plan: &Arc<PlanData>, k_xi: f64, dt: f64, calibrate: bool) -> bool {
        Arc::ptr_eq(&self.plan, plan)
            && self.control.options().calibration.enabled == calibrate
            && self.k_xi.to_bits() == k_xi.to_bits()
            && self.dt.to_bits() == dt.to_bits()
    }

    /// Ticks committed so far: the index of the tick of the current communication point.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The controller half of the loop.
    pub fn controller(&self) -> &PlanController {
        &self.control
    }

    /// Tick `ticks()` on the inputs (`inputs` laid out as in [`input`]), from the committed
    /// state, into `out`. A bad measured state (quaternion not unit within
    /// [`QUATERNION_TOLERANCE`], a non-finite value) is an error naming the variable, and the
    /// committed state is untouched. Allocates nothing.
    pub fn tick(&mut self, inputs: &[f64; INPUT_COUNT], out: &mut Outputs) -> Result<(), String> {
        let measured = measured_state(inputs)?;
        self.control.restore(&self.committed);
        let t = self.ticks as f64 * self.dt;
        let result = self.control.tick(t, &measured, &mut self.sample);
        if let Err(e) = result {
            self.control.restore(&self.committed);
            return Err(format!("plant = joints at plan time {t} s: {e}"));
        }
        fill_from_sample(
            &self.plan,
            self.k_xi,
            &self.sample,
            self.control.fell_at().is_some(),
            out,
        );
        fill_initial_posture(self.control.initial_posture(), out);
        fill_retiming(&self.control, &self.sample, out);
        Ok(())
    }

    /// How many re-timing events the committed ticks made.
    pub fn committed_retime_events(&self) -> usize {
        self.committed.retime_events()
    }

    /// Commits the tick computed last ([`Self::tick`]) and moves to the next one.
    pub fn commit(&mut self) {
        self.control.memory_into(&mut self.committed);
        self.ticks += 1;
    }

    /// The state to save.
    pub fn save(&self) -> JointsState {
        JointsState {
            committed: self.committed.clone(),
            ticks: self.ticks,
        }
    }

    /// Goes back (or forth) to a saved state of a controller of the same plan and parameters.
    pub fn restore(&mut self, state: &JointsState) {
        self.committed = state.committed.clone();
        self.control.restore(&self.committed);
        self.ticks = state.ticks;
    }

    /// Plan time (s) at which a tick found the robot fallen, if one did (committed ticks).
    pub fn fell_at(&self) -> Option<f64> {
        self.control.fell_at()
    }
}

/// The measured state of the `sensor.*` inputs. The quaternion is used as given (not
/// renormalised, so the controller sees exactly the importer's numbers) once its norm is 1
/// within [`QUATERNION_TOLERANCE`].
pub fn measured_state(u: &[f64; INPUT_COUNT]) -> Result<MeasuredState, String> {
    for i in input::SENSORS {
        if !u[i].is_finite() {
            return Err(format!("'{}' = {} is not finite", input_name(i), u[i]));
        }
    }
    let q = Quaternion::new(
        u[input::BASE_Q],
        u[input::BASE_Q + 1],
        u[input::BASE_Q + 2],
        u[input::BASE_Q + 3],
    );
    let norm = q.norm();
    if (norm - 1.0).abs() > QUATERNION_TOLERANCE {
        return Err(format!(
            "sensor.base.q.{{w,x,y,z}} = ({}, {}, {}, {}) has norm {norm}, not 1 within \
             {QUATERNION_TOLERANCE:e}: the torso orientation must be a unit quaternion",
            q.w, q.i, q.j, q.k
        ));
    }
    let v3 = |at: usize| Vector3::new(u[at], u[at + 1], u[at + 2]);
    let mut joints = [0.0; NUM_JOINTS];
    let mut rates = [0.0; NUM_JOINTS];
    joints.copy_from_slice(&u[input::Q..input::Q + NUM_JOINTS]);
    rates.copy_from_slice(&u[input::QD..input::QD + NUM_JOINTS]);
    Ok(MeasuredState {
        base: Isometry3::from_parts(
            Translation3::from(v3(input::BASE_P)),
            UnitQuaternion::new_unchecked(q),
        ),
        base_linear_velocity: v3(input::BASE_V),
        base_angular_velocity: v3(input::BASE_OMEGA),
        q: joints,
        q_dot: rates,
    })
}

/// The name of input `i`.
fn input_name(i: usize) -> &'static str {
    variables()
        .iter()
        .find(|v| v.slot == crate::variables::Slot::Input(i))
        .map_or("?", |v| v.name.as_str())
}
