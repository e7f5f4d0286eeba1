//! How well a run went: the numbers of `summary.json`, accumulated tick by tick.

use mcdcm_plant::{ModelError, NUM_LIMBS};
use mcdcm_robot::Limb;
use nalgebra::Vector3;
use serde::Serialize;

use crate::retime::{RetimeEvent, RetimeKind};
use crate::sample::Sample;
use crate::schedule::{PlannedEvent, Schedule};

/// A measured touch-down or lift-off is matched to a planned one of the same limb and kind
/// only within this window (s).
pub const EVENT_MATCH_WINDOW: f64 = 0.5;

/// The metrics of a run, as written to `summary.json`. SI units; angles in degrees where the
/// key says so.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Planner seed.
    pub seed: u64,
    /// Whether the robot fell (torso tilt or CoM error past the fall thresholds).
    pub fallen: bool,
    /// When it fell (s), if it did.
    pub fall_time_s: Option<f64>,
    /// RMS of |x − x_d| over all ticks (m), x the plant's own CoM (`Sample::com_true`: with a
    /// model error, where its mass really is, not where the controller's model puts it).
    pub com_rms_m: f64,
    /// Largest |x − x_d| (m).
    pub com_max_m: f64,
    /// |x − x_d| at the last tick (m).
    pub final_com_error_m: f64,
    /// Largest angle between the torso's z axis and the vertical (degrees).
    pub max_torso_tilt_deg: f64,
    /// Largest tangential displacement of a foot while it holds a contact and measures force,
    /// from where it first measured force in that hold (m).
    pub max_foot_slip_m: f64,
    /// The same for the hands (m).
    pub max_hand_slip_m: f64,
    /// Smallest distance between an end effector's contact box and an environment object
    /// other than the ground over the *flight* of the plan's swings (m): the ticks at which
    /// [`crate::LimbCommand::swinging`] holds, i.e. the reference is at least the stand-off
    /// from both the contact left and the contact reached, so a swing that rightly ends on a
    /// box top does not count its touch-down; `null` when no tick is in flight.
    pub min_swing_clearance_m: Option<f64>,
    /// Largest |measured − planned| time of a touch-down or lift-off (s); `null` when the plan
    /// has no contact changes.
    pub contact_timing_error_s: Option<f64>,
    /// Planned contact events.
    pub contact_events_planned: usize,
    /// Planned events with no measured event of the same limb and kind within ±0.5 s.
    pub contact_events_missed: usize,
    /// Largest measured normal force over the limb's f_z,max (−).
    pub max_contact_force_ratio: f64,
    /// Simulated time over wall-clock time of the loop (−).
    pub real_time_factor: f64,
    /// Simulated time (s).
    pub simulated_s: f64,
    /// Wall-clock time of the loop (s).
    pub wall_s: f64,
    /// Control and plant step Δt (s).
    pub dt_s: f64,
    /// Duration of the plan (s).
    pub plan_total_s: f64,
    /// Control ticks run.
    pub ticks: u64,
    /// Normal force above which an end effector counts as in contact (N).
    pub contact_threshold_n: f64,
    /// The push on the torso (`mcdcm run --push`), if any.
    pub push: Option<PushRecord>,
    /// Coulomb μ of every contact of the plant (−): a plant-only model error.
    pub friction: f64,
    /// Factor on every body's mass and inertia of the plant (−): a plant-only model error.
    pub mass_scale: f64,
    /// Shift of the plant's torso CoM in the torso frame (m): a plant-only model error.
    pub com_offset_m: [f64; 3],
    /// The plan's re-timing: how long the clock waited at the lift-offs, and each wait.
    pub retiming: RetimingSummary,
    /// The standing calibration before the plan, when the run had one
    /// ([`crate::CalibrationOptions`]); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibration: Option<crate::CalibrationResult>,
}

/// What the re-timing did in a run (`crate::Retimer`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct RetimingSummary {
    /// Total delay of plan time behind time at the last tick (s).
    pub delay_s: f64,
    /// Number of holds (gates closed).
    pub holds: usize,
    /// The events, in order (at most `crate::MAX_EVENTS`).
    pub events: Vec<RetimeEvent>,
    /// Events beyond those, not listed.
    pub dropped_events: usize,
}

/// A push as `summary.json` records it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PushRecord {
    /// When it starts (s, plan time).
    pub start_s: f64,
    /// Its force (N, world frame).
    pub force_n: [f64; 3],
    /// How long it lasts (s).
    pub duration_s: f64,
}

/// Running sums and extremes.
#[derive(Debug, Clone)]
pub struct Metrics {
    ticks: u64,
    sum_sq: f64,
    com_max: f64,
    last_error: f64,
    tilt_max: f64,
    foot_slip: f64,
    hand_slip: f64,
    clearance: Option<f64>,
    force_ratio: f64,
    anchor: [Option<Vector3<f64>>; NUM_LIMBS],
    in_contact: [bool; NUM_LIMBS],
    /// Measured events: limb index, time, touch-down.
    measured: Vec<(usize, f64, bool)>,
    fall_time: Option<f64>,
}

impl Metrics {
    /// Empty metrics; `initial_contact` is the plan's contact state at t = 0 (so the contacts
    /// the robot starts in are no events).
    pub fn new(initial_contact: [bool; NUM_LIMBS]) -> Self {
        Self {
            ticks: 0,
            sum_sq: 0.0,
            com_max: 0.0,
            last_error: 0.0,
            tilt_max: 0.0,
            foot_slip: 0.0,
            hand_slip: 0.0,
            clearance: None,
            force_ratio: 0.0,
            anchor: [None; NUM_LIMBS],
            in_contact: initial_contact,
            measured: Vec::with_capacity(64),
            fall_time: None,
        }
    }

    /// Adds one tick. `normals` are the contact normals of the limbs' planned contacts,
    /// `fz_max` their limits, `clearance` the smallest obstacle distance of the limbs in the
    /// flight of a swing this tick (`None` when none is).
    pub fn add(
        &mut self,
        s: &Sample,
        normals: &[Option<Vector3<f64>>; NUM_LIMBS],
        fz_max: &[f64; NUM_LIMBS],
        clearance: Option<f64>,
    ) {
        self.ticks += 1;
        let e = (s.com_true - s.com_ref).norm();
        self.sum_sq += e * e;
        self.com_max = self.com_max.max(e);
        self.last_error = e;
        self.tilt_max = self.tilt_max.max(s.torso_tilt);
        if let Some(c) = clearance {
            self.clearance = Some(self.clearance.map_or(c, |m: f64| m.min(c)));
        }
        for (l, limb) in Limb::ALL.into_iter().enumerate() {
            if fz_max[l] > 0.0 {
                self.force_ratio = self.force_ratio.max(s.normal_force[l] / fz_max[l]);
            }
            let touching = s.measured_contact[l];
            if touching != self.in_contact[l] {
                // Plan time: with the re-timing the planned events move with the clock.
                self.measured.push((l, s.plan_time, touching));
                self.in_contact[l] = touching;
            }
            match (s.planned_contact[l] && touching, normals[l]) {
                (true, Some(n)) => {
                    let anchor = *self.anchor[l].get_or_insert(s.ee_position[l]);
                    let d = s.ee_position[l] - anchor;
                    let slip = (d - n * n.dot(&d)).norm();
                    if limb.is_foot() {
                        self.foot_slip = self.foot_slip.max(slip);
                    } else {
                        self.hand_slip = self.hand_slip.max(slip);
                    }
                }
                _ => {
                    if !s.planned_contact[l] {
                        self.anchor[l] = None;
                    }
                }
            }
        }
    }

    /// Makes `self` equal to `other`, reusing its allocation (an FMU copies its committed
    /// metrics every tick; a derived `clone_from` would allocate).
    pub fn copy_from(&mut self, other: &Metrics) {
        let Metrics {
            ticks,
            sum_sq,
            com_max,
            last_error,
            tilt_max,
            foot_slip,
            hand_slip,
            clearance,
            force_ratio,
            anchor,
            in_contact,
            measured,
            fall_time,
        } = other;
        (self.ticks, self.sum_sq, self.com_max, self.last_error) =
            (*ticks, *sum_sq, *com_max, *last_error);
        (self.tilt_max, self.foot_slip, self.hand_slip) = (*tilt_max, *foot_slip, *hand_slip);
        (self.clearance, self.force_ratio) = (*clearance, *force_ratio);
        (self.anchor, self.in_contact, self.fall_time) = (*anchor, *in_contact, *fall_time);
        self.measured.clone_from(measured);
    }

    /// Records a fall at `t` (s).
    pub fn fell(&mut self, t: f64) {
        self.fall_time.get_or_insert(t);
    }

    /// Whether a fall was recorded.
    pub fn fallen(&self) -> bool {
        self.fall_time.is_some()
    }

    /// When the fall was recorded (s), if one was.
    pub fn fall_time(&self) -> Option<f64> {
        self.fall_time
    }

    /// RMS of |x − x_d| over the ticks so far (m); 0 before the first.
    pub fn com_rms(&self) -> f64 {
        if self.ticks > 0 {
            (self.sum_sq / self.ticks as f64).sqrt()
        } else {
            0.0
        }
    }

    /// Largest |x − x_d| so far (m).
    pub fn com_max(&self) -> f64 {
        self.com_max
    }

    /// |x − x_d| at the last tick (m).
    pub fn final_com_error(&self) -> f64 {
        self.last_error
    }

    /// Largest torso tilt so far (rad).
    pub fn max_tilt(&self) -> f64 {
        self.tilt_max
    }

    /// Largest foot slip so far (m), as `max_foot_slip_m`.
    pub fn foot_slip(&self) -> f64 {
        self.foot_slip
    }

    /// Largest hand slip so far (m), as `max_hand_slip_m`.
    pub fn hand_slip(&self) -> f64 {
        self.hand_slip
    }

    /// The values of the FMUs' `metrics.*` outputs (`mcdcm_fmi2::outputs::METRICS_NAMES`'s
    /// order): CoM RMS, max and final error (m), largest tilt (rad), foot and hand slip (m),
    /// the fall time (s; −1 while standing).
    pub fn fmu_outputs(&self) -> [f64; 7] {
        [
            self.com_rms(),
            self.com_max(),
            self.final_com_error(),
            self.max_tilt(),
            self.foot_slip(),
            self.hand_slip(),
            self.fall_time().unwrap_or(-1.0),
        ]
    }

    /// Largest timing error over the planned events, and how many found no measured match.
    fn timing(&self, planned: &[PlannedEvent]) -> (Option<f64>, usize) {
        let mut worst: Option<f64> = None;
        let mut missed = 0;
        for e in planned {
            let best = self
                .measured
                .iter()
                .filter(|(l, _, td)| *l == e.limb.index() && *td == e.touch_down)
                .map(|(_, t, _)| (t - e.time).abs())
                .fold(f64::INFINITY, f64::min);
            if best <= EVENT_MATCH_WINDOW {
                worst = Some(worst.map_or(best, |w: f64| w.max(best)));
            } else {
                missed += 1;
            }
        }
        (worst, missed)
    }

    /// The summary of the run so far.
    pub fn summary(
        &self,
        scenario: &str,
        seed: u64,
        schedule: &Schedule,
        dt: f64,
        plan_total: f64,
        wall_s: f64,
        contact_threshold: f64,
    ) -> Summary {
        let (timing, missed) = self.timing(&schedule.events);
        let simulated = self.ticks as f64 * dt;
        Summary {
            scenario: scenario.to_string(),
            seed,
            fallen: self.fallen(),
            fall_time_s: self.fall_time,
            com_rms_m: self.com_rms(),
            com_max_m: self.com_max(),
            final_com_error_m: self.final_com_error(),
            max_torso_tilt_deg: self.max_tilt().to_degrees(),
            max_foot_slip_m: self.foot_slip(),
            max_hand_slip_m: self.hand_slip(),
            min_swing_clearance_m: self.clearance,
            contact_timing_error_s: timing,
            contact_events_planned: schedule.events.len(),
            contact_events_missed: missed,
            max_contact_force_ratio: self.force_ratio,
            real_time_factor: if wall_s > 0.0 {
                simulated / wall_s
            } else {
                f64::INFINITY
            },
            simulated_s: simulated,
            wall_s,
            dt_s: dt,
            plan_total_s: plan_total,
            ticks: self.ticks,
            contact_threshold_n: contact_threshold,
            push: None,
            friction: ModelError::default().friction,
            mass_scale: ModelError::default().mass_scale,
            com_offset_m: [0.0; 3],
            retiming: RetimingSummary::default(),
            calibration: None,
        }
    }
}

impl RetimingSummary {
    /// The record of `retimer`'s clock.
    pub fn from_retimer(retimer: &crate::Retimer) -> Self {
        Self {
            delay_s: retimer.delay(),
            holds: retimer
                .events()
                .iter()
                .filter(|e| e.kind == RetimeKind::Hold)
                .count(),
            events: retimer.events().to_vec(),
            dropped_events: retimer.dropped_events(),
        }
    }
}
