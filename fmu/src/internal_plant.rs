//! `plant = internal`: the plan executed closed loop on the built-in rapier TORO with the
//! whole-body balance controller ([`mcdcm_sim::ClosedLoop`], the loop `mcdcm run` runs), and the
//! outputs of its last tick.
//!
//! Tick k runs at plan time k Δt, Δt = `controlPeriod`, and FMU time startTime + k Δt: it reads
//! the plant, runs the controller (DCM force (13), (14) at x_d, torso PD, wrench QP,
//! τ = −Σ Jᵀ F − Q_g) and advances the plant to the next tick. The loop is a function of the
//! plan and (Δt, K_ξ) alone — the measured-CoM inputs do not enter — and deterministic: the same
//! plan and options give bit-identical samples. So an FMU state only needs the tick count. The
//! loop keeps [`Checkpoints`] (a copy every 200 ticks and one at each fmi2GetFMUstate, at most
//! 16, about 0.2 MB each): going back to tick k restarts from the latest copy at or before k
//! and runs the ticks since, so rolling back to a state just taken costs one copy (under 1 ms).
//! Without a copy (a deserialized state in a fresh instance) the loop is rebuilt and replayed
//! from tick 0.

use std::path::Path;
use std::sync::Arc;

use mcdcm_control::BalanceGains;
use mcdcm_dcm::DcmController;
use mcdcm_planner::PlanOutcome;
use mcdcm_plant::{ModelError, Posture};
use mcdcm_record::{BackgroundRecorder, McapRecorder, RecordStats};
use mcdcm_robot::Limb;
use mcdcm_sim::{CalibrationOptions, Checkpoints, ClosedLoop, PlanController, Sample, SimOptions};
use nalgebra::Vector3;

use crate::controller::Outputs;
use crate::plan_data::PlanData;
use crate::variables::{STATUS_PLAN_ENDED, STATUS_WRENCH_DIVERGENT, bool_out, int_out, real_out};

/// The `push.*` history of a run: (tick k, force (N)) for each tick at which the force
/// changed; the force before the first entry is zero.
pub type PushLog = Vec<(u64, [f64; 3])>;

/// The closed loop of one instance and what it was built from.
pub struct InternalPlant {
    plan: Arc<PlanData>,
    k_xi: f64,
    dt: f64,
    model_error: ModelError,
    sim: ClosedLoop,
    /// The force each tick run so far applied.
    pushes: PushLog,
    /// Ticks up to this one replay `pushes` (a state went back or was restored); later ones
    /// apply the `push.*` inputs.
    replay_until: Option<u64>,
    /// Copies of `sim` to go back to.
    checkpoints: Checkpoints,
    /// The MCAP recording (`recordPath`), on its own thread.
    recorder: Option<BackgroundRecorder>,
}

fn put(out: &mut [f64], at: usize, v: &Vector3<f64>) {
    out[at] = v.x;
    out[at + 1] = v.y;
    out[at + 2] = v.z;
}

impl InternalPlant {
    /// Builds the loop of `plan` with control period `dt` (s), DCM gain `k_xi` (1/s) and the
    /// plant's `model_error`, and runs tick 0 under the force `push` (N), or, for a restored
    /// state, with `restored` = (its push history, its tick) the history's forces up to that
    /// tick. A plant, controller or option error is the message for the log.
    pub fn new(
        plan: Arc<PlanData>,
        k_xi: f64,
        dt: f64,
        model_error: ModelError,
        calibrate: bool,
        push: [f64; 3],
        restored: Option<(PushLog, u64)>,
    ) -> Result<InternalPlant, String> {
        let err = |e: mcdcm_sim::SimError| format!("internal plant: {e}");
        let exec = plan.exec.clone();
        let options = SimOptions {
            dt,
            gains: BalanceGains::with_k_xi(k_xi),
            model_error,
            calibration: CalibrationOptions::with_enabled(calibrate),
            ..SimOptions::default()
        };
        let sim = ClosedLoop::new(exec, options).map_err(err)?;
        let mut plant = InternalPlant {
            plan,
            k_xi,
            dt,
            model_error,
            sim,
            pushes: Vec::new(),
            replay_until: None,
            checkpoints: Checkpoints::default(),
            recorder: None,
        };
        if let Some((log, until)) = restored {
            plant.set_pushes(log, until);
        }
        plant
            .tick(push)
            .map_err(|e| format!("internal plant: {e}"))?;
        plant.checkpoints.save(&plant.sim);
        Ok(plant)
    }

    /// The force tick `k` applies: the logged one when it replays, else `push`, which is then
    /// logged.
    fn push_for(&mut self, k: u64, push: [f64; 3]) -> [f64; 3] {
        if self.replay_until.is_some_and(|u| k <= u) {
            return logged_push(&self.pushes, k);
        }
        self.replay_until = None;
        // Entries from tick k on belong to a future that was left (a state went back): the
        // log is ordered by tick, so they are at its end.
        while self.pushes.last().is_some_and(|(j, _)| *j >= k) {
            self.pushes.pop();
        }
        if logged_push(&self.pushes, k) != push {
            self.pushes.push((k, push));
        }
        push
    }

    /// Runs the next tick under the force `push` (unless it replays).
    fn tick(&mut self, push: [f64; 3]) -> Result<(), mcdcm_sim::SimError> {
        let f = self.push_for(self.sim.ticks(), push);
        self.sim.set_external_force(Some(Vector3::from(f)));
        self.sim.step().map(|_| ())
    }

    /// The forces of the ticks run so far.
    pub fn pushes(&self) -> &PushLog {
        &self.pushes
    }

    /// Takes the push history of a restored state: ticks up to `until` replay `log`.
    pub fn set_pushes(&mut self, log: PushLog, until: u64) {
        self.pushes = log;
        self.replay_until = Some(until);
    }

    /// Whether the ticks up to `k` applied the forces of `log`.
    pub fn same_pushes_up_to(&self, log: &PushLog, k: u64) -> bool {
        let upto =
            |l: &PushLog| -> PushLog { l.iter().filter(|(j, _)| *j <= k).copied().collect() };
        upto(&self.pushes) == upto(log)
    }

    /// Starts recording to the MCAP file `path` (created or truncated), beginning with the
    /// current tick: the file `mcdcm run` writes as run.mcap. Encoding (and compression,
    /// if chosen) runs on a worker thread; a tick only queues its sample.
    pub fn start_recording(&mut self, path: &str) -> Result<(), String> {
        let plan = &self.plan;
        let outcome = PlanOutcome::known(
            plan.durations.clone(),
            plan.transitions.clone(),
            plan.total,
            plan.key.seed,
        );
        let plan_json = serde_json::to_value(outcome.to_json(&plan.scenario))
            .map_err(|e| format!("recordPath {path}: {e}"))?;
        let config = self.sim.plant().config().clone();
        let recorder = McapRecorder::create(Path::new(path), self.sim.plan(), &plan_json, &config)
            .map_err(|e| format!("recordPath: {e}"))?;
        let mut recorder =
            BackgroundRecorder::start(recorder).map_err(|e| format!("recordPath: {e}"))?;
        recorder
            .write(self.sim.last_sample())
            .map_err(|e| format!("recordPath: {e}"))?;
        self.recorder = Some(recorder);
        Ok(())
    }

    /// Whether this loop records.
    pub fn recording(&self) -> bool {
        self.recorder.is_some()
    }

    /// Finishes the recording, if any, and returns its statistics.
    pub fn finish_recording(mut self) -> Result<Option<RecordStats>, String> {
        match self.recorder.take() {
            Some(r) => r.finish().map(Some).map_err(|e| format!("recordPath: {e}")),
            None => Ok(None),
        }
    }

    /// Whether this loop belongs to `plan` (the same one, or one with the same scenario, seed,
    /// durations and transitions, as a deserialized state rebuilds) with these parameters.
    pub fn fits(
        &self,
        plan: &Arc<PlanData>,
        k_xi: f64,
        dt: f64,
        model_error: &ModelError,
        calibrate: bool,
    ) -> bool {
        let same_error = self.model_error.friction.to_bits() == model_error.friction.to_bits()
            && self.model_error.mass_scale.to_bits() == model_error.mass_scale.to_bits()
            && (0..3).all(|i| {
                self.model_error.com_offset[i].to_bits() == model_error.com_offset[i].to_bits()
            });
        let same_plan = Arc::ptr_eq(&self.plan, plan)
            || (self.plan.key == plan.key
                && self.plan.durations == plan.durations
                && self.plan.transitions == plan.transitions
                && self.plan.total.to_bits() == plan.total.to_bits());
        same_plan
            && same_error
            && self.sim.options().calibration.enabled == calibrate
            && self.k_xi.to_bits() == k_xi.to_bits()
            && self.dt.to_bits() == dt.to_bits()
    }

    /// Index k of the last tick run (whose sample the outputs show).
    pub fn last_tick(&self) -> u64 {
        self.sim.ticks() - 1
    }

    /// Runs the ticks up to and including tick `k`; nothing when it is already there or past.
    /// Each new tick applies the force `push` (N, world frame) to the torso; a tick that
    /// replays (after going back) applies the force it had. Returns the plan time (s) of the
    /// tick at which the robot was first found fallen, if that happened in these ticks.
    pub fn advance_to(&mut self, k: u64, push: [f64; 3]) -> Result<Option<f64>, String> {
        let mut fell_at = None;
        while self.sim.ticks() <= k {
            let (was_fallen, t) = (self.sim.fallen(), self.sim.time());
            self.tick(push)
                .map_err(|e| format!("internal plant at plan time {t} s: {e}"))?;
            if let Some(r) = self.recorder.as_mut() {
                r.write(self.sim.last_sample())
                    .map_err(|e| format!("recordPath: {e}"))?;
            }
            self.checkpoints.offer(&self.sim);
            if !was_fallen && self.sim.fallen() {
                fell_at = Some(t);
            }
        }
        Ok(fell_at)
    }

    /// Keeps a copy of the loop at its current tick (an FMU state is being taken), so that
    /// going back to it costs one copy.
    pub fn checkpoint(&mut self) {
        self.checkpoints.save(&self.sim);
    }

    /// Goes back to the latest checkpoint at or before tick `k`, ending a recording (a
    /// recording does not jump back). Returns that checkpoint's last tick, or `None` (nothing
    /// changed) when there is none. [`Self::advance_to`] then runs the ticks up to `k`.
    pub fn rewind_to(&mut self, k: u64) -> Result<Option<u64>, String> {
        let Some(copy) = self.checkpoints.latest_up_to(k + 1) else {
            return Ok(None);
        };
        if let Some(r) = self.recorder.take() {
            r.finish().map_err(|e| format!("recordPath: {e}"))?;
        }
        self.sim = copy;
        self.replay_until = Some(k);
        Ok(Some(self.last_tick()))
    }

    /// Whether the robot has fallen.
    pub fn fallen(&self) -> bool {
        self.sim.fallen()
    }

    /// The re-timing events of the loop so far (`mcdcm_sim::Retimer`).
    pub fn retime_events(&self) -> &[mcdcm_sim::RetimeEvent] {
        self.sim.controller().retimer().events()
    }

    /// The record of the last tick.
    pub fn sample(&self) -> &Sample {
        self.sim.last_sample()
    }

    /// The outputs of the last tick's sample (the references, measured state, wrenches, joints
    /// and status) and the starting posture `init.*`.
    pub fn fill(&self, out: &mut Outputs) {
        fill_from_sample(
            &self.plan,
            self.k_xi,
            self.sim.last_sample(),
            self.fallen(),
            out,
        );
        fill_initial_posture(self.sim.controller().initial_posture(), out);
        fill_retiming(self.sim.controller(), self.sim.last_sample(), out);
        let r = &mut out.reals[real_out::METRICS..real_out::METRICS + real_out::METRICS_COUNT];
        r.copy_from_slice(&self.sim.metrics().fmu_outputs());
    }
}

/// The force `log` holds for tick `k` (N): its last entry at or before `k`, else zero.
fn logged_push(log: &PushLog, k: u64) -> [f64; 3] {
    log.iter()
        .rev()
        .find(|(j, _)| *j <= k)
        .map_or([0.0; 3], |(_, f)| *f)
}

/// `retiming.*`: the plan time of the sample `s` and the delay of `control`'s clock after it.
pub(crate) fn fill_retiming(control: &PlanController, s: &Sample, out: &mut Outputs) {
    let r = &mut out.reals;
    r[real_out::RETIMING] = s.plan_time;
    r[real_out::RETIMING + 1] = control.retimer().delay();
}

/// `init.*`: the posture the controller starts from.
pub(crate) fn fill_initial_posture(posture: &Posture, out: &mut Outputs) {
    let r = &mut out.reals;
    put(r, real_out::INIT, &posture.base.translation.vector);
    let q = posture.base.rotation.quaternion();
    r[real_out::INIT + 3..real_out::INIT + 7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    r[real_out::INIT + 7..real_out::INIT + 31].copy_from_slice(&posture.q);
}

/// The outputs of one tick's [`Sample`] `s` of the plan `plan` with gain `k_xi` (1/s): the
/// references (x_d, ẋ_d, ẍ_d, ξ_d, ν_d), measured state, commanded and measured wrenches,
/// joints (the row `mcdcm run` writes for it), the limbs' references from the plan at the
/// sample's time, and f of eq. (13) at the measured CoM (the balance controller's DCM force).
/// Allocates nothing.
pub(crate) fn fill_from_sample(
    plan: &PlanData,
    k_xi: f64,
    s: &Sample,
    fallen: bool,
    out: &mut Outputs,
) {
    let robot = &plan.scenario.robot;
    let b = plan.trajectory.b();
    let r = &mut out.reals;
    put(r, real_out::X_D, &s.com_ref);
    put(r, real_out::XDOT_D, &s.com_vel_ref);
    put(r, real_out::XDDOT_D, &s.com_acc_ref);
    put(r, real_out::XI_D, &s.dcm_ref);
    put(r, real_out::NU_D, &s.vrp_ref);
    put(r, real_out::XI, &s.dcm);
    put(r, real_out::E_XI, &(s.dcm - s.dcm_ref));
    let controller = DcmController::new(robot.mass, b, Vector3::repeat(k_xi));
    let f = controller.force(
        &s.com,
        &s.com_vel,
        &s.com_ref,
        &s.com_vel_ref,
        &s.com_acc_ref,
    ); // (13), (14)
    put(r, real_out::F, &f);
    r[real_out::TOTAL] = plan.total;
    r[real_out::W_DIV] = s.w_div;
    let t_ref = s.plan_time.min(plan.total);
    for limb in Limb::ALL {
        let l = limb.index();
        let base = real_out::LIMBS + l * real_out::LIMB_STRIDE;
        r[base..base + 6].copy_from_slice(s.wrench_cmd[l].as_slice());
        let p_d = plan.timeline.reference(limb, t_ref);
        put(r, base + real_out::P_D, &p_d.unwrap_or_else(Vector3::zeros));
        out.bools[bool_out::HAS_REFERENCE + l] = p_d.is_some();
        out.bools[bool_out::ACTIVE + l] = plan.stance_active[s.stance][l];
        let m = real_out::MEASURED + l * real_out::MEASURED_STRIDE;
        r[m..m + 6].copy_from_slice(s.wrench[l].as_slice());
        r[m + 6] = s.normal_force[l];
        out.bools[bool_out::MEASURED_CONTACT + l] = s.measured_contact[l];
    }
    put(r, real_out::PLANT_COM, &s.com);
    put(r, real_out::PLANT_COMDOT, &s.com_vel);
    put(r, real_out::PLANT_NU, &s.vrp);
    put(r, real_out::PLANT_BASE, &s.base_position);
    let q = s.torso.quaternion();
    r[real_out::TORSO_Q..real_out::TORSO_Q + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    r[real_out::TORSO_TILT] = s.torso_tilt;
    r[real_out::Q..real_out::Q + 24].copy_from_slice(&s.q);
    r[real_out::TAU..real_out::TAU + 24].copy_from_slice(&s.tau);
    put(r, real_out::ESTIMATE, &s.com_offset_estimate);
    put(r, real_out::ESTIMATE + 3, &s.com_shift);
    put(r, real_out::ESTIMATE + 6, &s.force_estimate);
    out.bools[bool_out::FALLEN] = fallen;
    out.ints[int_out::STANCE] = s.stance as i32;
    let mut status = 0;
    if s.plan_time > plan.total {
        status |= STATUS_PLAN_ENDED;
    }
    if s.w_div > plan.scenario.params.w_div_max {
        status |= STATUS_WRENCH_DIVERGENT;
    }
    out.ints[int_out::STATUS] = status;
}
