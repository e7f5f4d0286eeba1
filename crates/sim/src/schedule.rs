//! What each limb does when: the plan's holds and swings (Sec. V-B) completed for execution.
//!
//! The planner's timeline gives a limb a reference only between its first and last contact.
//! A robot needs more: a limb whose first contact comes after t = 0 *approaches* it from a
//! stand-off point `standoff` metres off the contact along its normal (where the limb starts),
//! over the last `approach_time` seconds before the planned touch-down (a contact at
//! t₁ < `approach_time` from `standoff · t₁ / approach_time` off, over t₁, so the approach is
//! never faster than a full one); after its last contact,
//! if that ends before the plan does, it *retreats* to the stand-off point and stays there.
//! A limb without contacts keeps its initial joint posture.
//!
//! Each hold that follows a motion ramps its contact's force bounds up from 0 over
//! `force_ramp_time` after the planned touch-down; each hold followed by a motion ramps them
//! down to 0 over `force_ramp_time` before the planned lift-off, so forces never jump.

use mcdcm_control::{LimbTask, PoseReference};
use mcdcm_planner::swing::{Swing, quintic};
use mcdcm_planner::timeline::LimbPhase;
use mcdcm_robot::{LIMB_COUNT, Limb};
use mcdcm_wrench::ContactLimits;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::plan::ExecutionPlan;

/// Options of the schedule (s, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleOptions {
    /// Stand-off distance of an approach or retreat along the contact normal (m).
    pub standoff: f64,
    /// Longest time a limb takes to approach its first contact (s); less if the contact comes
    /// earlier.
    pub approach_time: f64,
    /// Time a limb takes to retreat from its last contact (s).
    pub retreat_time: f64,
    /// Duration of the force ramps at touch-down and lift-off (s); at most half a hold.
    pub force_ramp_time: f64,
}

impl Default for ScheduleOptions {
    /// 2 cm stand-off (with 5 cm the hands met their surfaces at 3 cm/s and the one-step impact
    /// reached 1.4 f_z,max; with 2 cm about 1 f_z,max), 0.5 s approach, 0.5 s retreat, 0.1 s ramps.
    fn default() -> Self {
        Self {
            standoff: 0.02,
            approach_time: 0.5,
            retreat_time: 0.5,
            force_ramp_time: 0.1,
        }
    }
}

/// One phase of a limb, on [t_start, t_end).
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Start (s).
    pub t_start: f64,
    /// End (s); +∞ for the last phase.
    pub t_end: f64,
    /// What the limb does.
    pub kind: PhaseKind,
}

/// What a limb does during a phase.
#[derive(Debug, Clone, PartialEq)]
pub enum PhaseKind {
    /// Keeps its initial joint posture (a limb that never makes contact).
    Free,
    /// Holds a contact.
    Hold {
        /// Index into [`Schedule::contacts`].
        contact: usize,
        /// Ramp the force bounds up after `t_start`.
        ramp_in: bool,
        /// Ramp them down before `t_end`.
        ramp_out: bool,
    },
    /// Moves along a path (a planned swing, an approach, a retreat, or a constant point).
    Move {
        /// The path, eq. (22) pieces.
        path: Swing,
        /// Orientation at the start.
        from: UnitQuaternion<f64>,
        /// Orientation at the end.
        to: UnitQuaternion<f64>,
        /// Whether this is a swing of the plan between two contacts (clearance is measured
        /// on these).
        planned_swing: bool,
    },
}

/// A contact a limb holds at some time.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledContact {
    /// Name in the scenario.
    pub name: String,
    /// The limb.
    pub limb: Limb,
    /// Contact point (m).
    pub position: Vector3<f64>,
    /// Contact frame (z the surface normal).
    pub rotation: UnitQuaternion<f64>,
    /// The planner's limits.
    pub limits: ContactLimits,
}

/// A planned contact event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedEvent {
    /// The limb.
    pub limb: Limb,
    /// When (s).
    pub time: f64,
    /// `true` for a touch-down, `false` for a lift-off.
    pub touch_down: bool,
}

/// The phases of every limb.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Phases of each limb in time order, by [`Limb::index`]; they cover [0, ∞).
    pub limbs: [Vec<Phase>; LIMB_COUNT],
    /// The contacts the phases refer to.
    pub contacts: Vec<ScheduledContact>,
    /// Planned touch-downs and lift-offs, in limb then time order.
    pub events: Vec<PlannedEvent>,
    /// Options used.
    pub options: ScheduleOptions,
}

/// What a limb is to do at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbCommand {
    /// The controller task.
    pub task: LimbTask,
    /// Whether the plan has the limb in contact now (a hold phase).
    pub holding: bool,
    /// Whether the limb is in the *flight* of a planned swing now: in a swing of the plan
    /// between two contacts, with its reference point at least [`ScheduleOptions::standoff`]
    /// from both the contact it left and the contact it reaches. Lift-off and touch-down (the
    /// reference within the stand-off of a contact point) are not flight: there the end
    /// effector rightly touches the surface it leaves or lands on, so the swing clearance of
    /// `summary.json` is measured only in flight.
    pub swinging: bool,
    /// The surface normal of the contact held now (the z axis of its frame), if holding.
    pub contact_normal: Option<Vector3<f64>>,
}

fn to_quaternion(m: &Matrix3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m))
}

impl Schedule {
    /// The schedule of `plan`.
    pub fn new(plan: &ExecutionPlan, options: ScheduleOptions) -> Self {
        let scenario = &plan.scenario;
        let mut contacts: Vec<ScheduledContact> = Vec::new();
        let mut events = Vec::new();
        let mut limbs: [Vec<Phase>; LIMB_COUNT] = Default::default();
        for limb in Limb::ALL {
            let params = scenario.robot.limb(limb);
            let limits = ContactLimits {
                mu: params.mu,
                fz_min: params.fz_min,
                fz_max: params.fz_max,
                tau_z_max: params.tau_z_max,
                cop_min: params.cop_min,
                cop_max: params.cop_max,
            };
            let source = &plan.timeline.phases[limb.index()];
            let phases = &mut limbs[limb.index()];
            if source.is_empty() {
                phases.push(Phase {
                    t_start: 0.0,
                    t_end: f64::INFINITY,
                    kind: PhaseKind::Free,
                });
                continue;
            }
            let mut holds: Vec<(usize, f64, f64)> = Vec::new(); // contact, start, end
            for phase in source {
                if let LimbPhase::Hold {
                    first_stance,
                    t_start,
                    t_end,
                    last_stance,
                    ..
                } = phase
                {
                    let c = scenario.stances[*first_stance]
                        .contact_of(limb)
                        .expect("a hold's first stance has the limb's contact");
                    contacts.push(ScheduledContact {
                        name: c.name.clone(),
                        limb,
                        position: c.position,
                        rotation: to_quaternion(&c.rotation),
                        limits,
                    });
                    let end = if *last_stance + 1 == scenario.stance_count() {
                        f64::INFINITY
                    } else {
                        *t_end
                    };
                    holds.push((contacts.len() - 1, *t_start, end));
                }
            }
            let standoff =
                |c: &ScheduledContact| c.position + options.standoff * (c.rotation * Vector3::z());
            // Approach to the first contact.
            let (first, first_start, _) = holds[0];
            if first_start > 0.0 {
                let c = &contacts[first];
                let t_a = (first_start - options.approach_time).max(0.0);
                // A contact sooner than `approach_time` is approached from proportionally
                // nearer, so the approach is never faster than a full one.
                let near = (first_start / options.approach_time).min(1.0);
                let s = c.position + near * (standoff(c) - c.position);
                if t_a > 0.0 {
                    phases.push(park(s, c.rotation, 0.0, t_a, &params.v_max));
                }
                phases.push(Phase {
                    t_start: t_a,
                    t_end: first_start,
                    kind: PhaseKind::Move {
                        path: Swing::new(vec![s, c.position], t_a, first_start, &params.v_max),
                        from: c.rotation,
                        to: c.rotation,
                        planned_swing: false,
                    },
                });
                events.push(PlannedEvent {
                    limb,
                    time: first_start,
                    touch_down: true,
                });
            }
            // Holds and the planned swings between them.
            let mut swings = source.iter().filter_map(|p| match p {
                LimbPhase::Swing { swing, .. } => Some(swing),
                LimbPhase::Hold { .. } => None,
            });
            for (i, &(contact, t_start, t_end)) in holds.iter().enumerate() {
                let last = i + 1 == holds.len();
                let ramp_in = t_start > 0.0;
                let ramp_out = t_end.is_finite();
                phases.push(Phase {
                    t_start,
                    t_end,
                    kind: PhaseKind::Hold {
                        contact,
                        ramp_in,
                        ramp_out,
                    },
                });
                if !ramp_out {
                    continue;
                }
                events.push(PlannedEvent {
                    limb,
                    time: t_end,
                    touch_down: false,
                });
                if !last {
                    let swing = swings.next().expect("a swing between two holds").clone();
                    let next = holds[i + 1].0;
                    phases.push(Phase {
                        t_start: swing.t_start,
                        t_end: swing.t_end,
                        kind: PhaseKind::Move {
                            path: swing,
                            from: contacts[contact].rotation,
                            to: contacts[next].rotation,
                            planned_swing: true,
                        },
                    });
                    events.push(PlannedEvent {
                        limb,
                        time: holds[i + 1].1,
                        touch_down: true,
                    });
                } else {
                    // Retreat after the last contact.
                    let c = &contacts[contact];
                    let s = standoff(c);
                    let t_r = t_end + options.retreat_time;
                    phases.push(Phase {
                        t_start: t_end,
                        t_end: t_r,
                        kind: PhaseKind::Move {
                            path: Swing::new(vec![c.position, s], t_end, t_r, &params.v_max),
                            from: c.rotation,
                            to: c.rotation,
                            planned_swing: false,
                        },
                    });
                    phases.push(park(s, c.rotation, t_r, f64::INFINITY, &params.v_max));
                }
            }
        }
        Self {
            limbs,
            contacts,
            events,
            options,
        }
    }

    /// The phase of `limb` at `t` (s); t < 0 counts as 0.
    pub fn phase(&self, limb: Limb, t: f64) -> &Phase {
        let phases = &self.limbs[limb.index()];
        phases
            .iter()
            .find(|p| t < p.t_end)
            .unwrap_or_else(|| phases.last().expect("every limb has a phase"))
    }

    /// The world pose each limb starts in, `None` for a free limb (it starts in the nominal
    /// joint posture).
    pub fn initial_pose(&self, limb: Limb) -> Option<Isometry3<f64>> {
        let phase = self.phase(limb, 0.0);
        match &phase.kind {
            PhaseKind::Free => None,
            PhaseKind::Hold { contact, .. } => {
                let c = &self.contacts[*contact];
                Some(Isometry3::from_parts(
                    Translation3::from(c.position),
                    c.rotation,
                ))
            }
            PhaseKind::Move { path, from, .. } => Some(Isometry3::from_parts(
                Translation3::from(path.position(0.0)),
                *from,
            )),
        }
    }

    /// What `limb` is to do at `t` (s).
    pub fn command(&self, limb: Limb, t: f64) -> LimbCommand {
        let phase = self.phase(limb, t);
        match &phase.kind {
            PhaseKind::Free => LimbCommand {
                task: LimbTask::Posture,
                holding: false,
                swinging: false,
                contact_normal: None,
            },
            PhaseKind::Hold {
                contact,
                ramp_in,
                ramp_out,
            } => {
                let ramp = self
                    .options
                    .force_ramp_time
                    .min(0.5 * (phase.t_end - phase.t_start));
                let mut scale: f64 = 1.0;
                if ramp > 0.0 {
                    if *ramp_in {
                        scale = scale.min((t - phase.t_start) / ramp);
                    }
                    if *ramp_out {
                        scale = scale.min((phase.t_end - t) / ramp);
                    }
                }
                let c = &self.contacts[*contact];
                LimbCommand {
                    task: LimbTask::Contact {
                        limits: c.limits,
                        scale: scale.clamp(0.0, 1.0),
                    },
                    holding: true,
                    swinging: false,
                    contact_normal: Some(c.rotation * Vector3::z()),
                }
            }
            PhaseKind::Move {
                path,
                from,
                to,
                planned_swing,
            } => {
                let duration = phase.t_end - phase.t_start;
                let progress = if duration.is_finite() && duration > 0.0 {
                    quintic(((t - phase.t_start) / duration).clamp(0.0, 1.0)).0
                } else {
                    1.0
                };
                let orientation = from.try_slerp(to, progress, 1e-9).unwrap_or(*to);
                let position = path.position(t);
                let in_flight = *planned_swing && {
                    let off = |p: Option<&Vector3<f64>>| {
                        p.is_none_or(|p| (position - p).norm() >= self.options.standoff)
                    };
                    off(path.points.first()) && off(path.points.last())
                };
                LimbCommand {
                    task: LimbTask::Track(PoseReference {
                        position,
                        velocity: path.velocity(t),
                        acceleration: path.acceleration(t),
                        orientation,
                    }),
                    holding: false,
                    swinging: in_flight,
                    contact_normal: None,
                }
            }
        }
    }
}

/// A constant point held from `t_start` to `t_end`.
fn park(
    point: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
    t_start: f64,
    t_end: f64,
    v_max: &Vector3<f64>,
) -> Phase {
    let end = if t_end.is_finite() {
        t_end
    } else {
        t_start + 1.0
    };
    Phase {
        t_start,
        t_end,
        kind: PhaseKind::Move {
            path: Swing::new(vec![point, point], t_start, end, v_max),
            from: rotation,
            to: rotation,
            planned_swing: false,
        },
    }
}
