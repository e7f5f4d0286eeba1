//! The whole planner of Sec. V-D: the randomized search, Algorithm 2, and the plan it yields.

use std::collections::BTreeMap;
use std::time::Instant;

use mcdcm_robot::{Joint, Limb};
use mcdcm_wrench::{ActiveSetSolver, ClarabelSolver, WrenchSolver};

use crate::check_stats::CheckStats;
use crate::checker::{Candidate, Checker, Evaluation, Mode, plan_segments};
use crate::failure::{Constraint, Failure};
use crate::improve::improve;
use crate::margin::{SampleMargins, sample_margins};
use crate::plan_json::*;
use crate::scenario::Scenario;
use crate::search::initial_search;
use crate::timeline::Timeline;

/// Which wrench QP solver the planner uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverKind {
    /// clarabel, the interior-point reference.
    Clarabel,
    /// The dense dual active-set solver, checked against clarabel on random instances.
    #[default]
    ActiveSet,
}

impl SolverKind {
    /// A fresh solver of this kind.
    pub fn make(self) -> Box<dyn WrenchSolver> {
        match self {
            SolverKind::Clarabel => Box::new(ClarabelSolver::new()),
            SolverKind::ActiveSet => Box::new(ActiveSetSolver::new()),
        }
    }
}

/// Options of one planning run.
#[derive(Debug, Clone, Default)]
pub struct PlanOptions {
    /// Seed of the randomized search; the scenario's when `None`.
    pub seed: Option<u64>,
    /// The wrench QP solver.
    pub solver: SolverKind,
}

/// Progress of a planning run, for progress bars.
#[derive(Debug, Clone, Copy)]
pub enum Progress {
    /// The search finished an iteration: (iteration, I_max, fewest infeasible samples).
    Search(usize, usize, usize),
    /// Algorithm 2 finished segment j of M.
    Improve(usize, usize),
}

/// The result of planning: feasible or not, always with the best durations found.
#[derive(Debug, Clone)]
pub struct PlanOutcome {
    /// Whether the plan is feasible.
    pub feasible: bool,
    /// The first failure when it is not.
    pub failure: Option<Failure>,
    /// Durations after the search (or as fixed by the scenario) (s).
    pub initial_durations: Vec<f64>,
    /// Final durations (s).
    pub durations: Vec<f64>,
    /// Transition times of the final durations (s).
    pub transitions: Vec<f64>,
    /// Total duration (s).
    pub total: f64,
    /// Time of the search phase (s).
    pub initial_s: f64,
    /// Time of Algorithm 2 (s).
    pub improve_s: f64,
    /// QPs solved.
    pub qp_count: u64,
    /// Wrench checks (samples, or corners of the margin's square) decided by a certificate,
    /// without a QP.
    pub certified: u64,
    /// Search iterations.
    pub iterations: usize,
    /// Candidates evaluated by the search.
    pub evaluations: usize,
    /// Candidates checked by Algorithm 2.
    pub improve_checks: usize,
    /// The seed used.
    pub seed: u64,
    /// Name of the wrench solver.
    pub solver: &'static str,
    /// The per-sample margins of the final plan ([`PlanOutcome::compute_margins`]), `None`
    /// until computed; never part of the planning time.
    pub margins: Option<SampleMargins>,
}

/// Plans `scenario`. Never fails: an infeasible scenario is an outcome.
pub fn plan(
    scenario: &Scenario,
    options: &PlanOptions,
    progress: &mut dyn FnMut(Progress),
) -> PlanOutcome {
    plan_profiled(scenario, options, progress).0
}

/// [`plan`], with the counters of how its wrench checks were decided (the same plan: the
/// counters change nothing).
pub fn plan_profiled(
    scenario: &Scenario,
    options: &PlanOptions,
    progress: &mut dyn FnMut(Progress),
) -> (PlanOutcome, CheckStats) {
    let (o, s, _) = plan_recorded(scenario, options, false, progress);
    (o, s)
}

/// [`plan_profiled`], and with `record` every candidate the planner checked, in order (the
/// same plan: recording changes nothing, but its copies are inside the planning time).
pub fn plan_recorded(
    scenario: &Scenario,
    options: &PlanOptions,
    record: bool,
    progress: &mut dyn FnMut(Progress),
) -> (PlanOutcome, CheckStats, Vec<Candidate>) {
    let seed = options.seed.unwrap_or(scenario.seed);
    let mut checker = Checker::new(scenario, options.solver);
    if record {
        checker.start_log();
    }
    let i_max = scenario.params.i_max;

    let start = Instant::now();
    let (initial_durations, search_eval, iterations, evaluations) = match &scenario.fixed_durations
    {
        Some(d) => {
            let e = checker.evaluate(d, Mode::Count);
            (d.clone(), e, 0, 1)
        }
        None => {
            let r = initial_search(&mut checker, scenario, seed, &mut |it, best| {
                progress(Progress::Search(it, i_max, best))
            });
            (r.durations, r.evaluation, r.iterations, r.evaluations)
        }
    };
    let initial_s = start.elapsed().as_secs_f64();

    let start = Instant::now();
    let mut durations = initial_durations.clone();
    let mut improve_checks = 0;
    if search_eval.feasible && scenario.fixed_durations.is_none() && scenario.params.improve {
        improve_checks = improve(&mut checker, scenario, &mut durations, &mut |j, m| {
            progress(Progress::Improve(j, m))
        });
    }
    let improve_s = start.elapsed().as_secs_f64();

    let final_eval: Evaluation = if durations == initial_durations {
        search_eval
    } else {
        checker.evaluate(&durations, Mode::Count)
    };
    let outcome = PlanOutcome {
        feasible: final_eval.feasible,
        failure: final_eval.failure,
        initial_durations,
        durations,
        transitions: final_eval.transitions,
        total: final_eval.total,
        initial_s,
        improve_s,
        qp_count: checker.qp_count(),
        certified: checker.certified_count(),
        iterations,
        evaluations,
        improve_checks,
        seed,
        solver: checker.solver_name(),
        margins: None,
    };
    (outcome, checker.stats().clone(), checker.take_log())
}

/// [`plan`], then the per-sample margins of the final plan ([`PlanOutcome::compute_margins`]),
/// timed apart from the planning.
pub fn plan_with_margins(
    scenario: &Scenario,
    options: &PlanOptions,
    progress: &mut dyn FnMut(Progress),
) -> PlanOutcome {
    let mut o = plan(scenario, options, progress);
    o.compute_margins(scenario, options.solver);
    o
}

fn v3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl PlanOutcome {
    /// Computes the per-sample margins h_k of the final plan ([`sample_margins`]) with solvers
    /// of `kind` and keeps them in [`PlanOutcome::margins`].
    pub fn compute_margins(&mut self, scenario: &Scenario, kind: SolverKind) {
        self.margins = Some(sample_margins(
            scenario,
            &self.durations,
            &self.transitions,
            kind,
        ));
    }

    /// The smallest per-sample margin (m) with its time (s) and stance index, when computed.
    pub fn min_margin(&self, scenario: &Scenario) -> Option<(f64, f64, usize)> {
        let (k, h) = self.margins.as_ref()?.min()?;
        let t = k as f64 * scenario.params.dt;
        let stance = self.transitions.iter().filter(|&&tr| t >= tr).count();
        Some((h, t, stance))
    }

    /// The plan file of this outcome, with one sample per Δt.
    pub fn to_json(&self, scenario: &Scenario) -> PlanJson {
        let robot = &scenario.robot;
        let p = &scenario.params;
        let mut segments = Vec::new();
        let solved = plan_segments(scenario, &self.durations, &mut segments);
        let b = robot.time_constant();
        // The scenario's ranges keep the trajectory finite; should it not be (an outcome with
        // a `non_finite` failure), the plan file has no samples.
        let traj = solved
            .and_then(|()| mcdcm_dcm::Trajectory::new(b, scenario.x0, scenario.xi_end, &segments))
            .ok();
        let timeline = Timeline::build(scenario, &self.transitions, self.total);
        let n_samples = match &traj {
            Some(_) => (self.total / p.dt + 1e-9).floor() as usize + 1,
            None => 0,
        };
        let mut samples = Vec::with_capacity(n_samples);
        let min_margin = self.min_margin(scenario);
        let mut stance = 0;
        for k in 0..n_samples {
            let t = k as f64 * p.dt;
            while stance < self.transitions.len() && t >= self.transitions[stance] {
                stance += 1;
            }
            let Some(s) = traj.as_ref().map(|traj| traj.eval(t)) else {
                break;
            };
            let ee = Limb::ALL
                .into_iter()
                .map(|l| {
                    (
                        l.name().to_string(),
                        timeline.reference(l, t).map(|v| v3(&v)),
                    )
                })
                .collect();
            samples.push(SampleJson {
                t,
                stance,
                com: v3(&s.com),
                com_vel: v3(&s.com_vel),
                com_acc: v3(&s.com_acc),
                dcm: v3(&s.dcm),
                vrp: v3(&s.vrp),
                ee,
                margin: self
                    .margins
                    .as_ref()
                    .and_then(|m| m.margins.get(k).copied()),
            });
        }
        PlanJson {
            format: "mcdcm-plan".into(),
            version: PLAN_FORMAT_VERSION,
            scenario: scenario.name.clone(),
            seed: self.seed,
            solver: self.solver.into(),
            feasible: self.feasible,
            failure: self.failure.map(|f| failure_json(&f)),
            robot: RobotJson {
                name: robot.name.clone(),
                mass: robot.mass,
                gravity: robot.gravity,
                dz_vrp: robot.dz_vrp,
                limbs: Limb::ALL
                    .into_iter()
                    .map(|l| {
                        let q = robot.limb(l);
                        (
                            l.name().to_string(),
                            LimbJson {
                                joint_offset: v3(&q.joint_offset),
                                q_min: q.q_min,
                                q_max: q.q_max,
                                v_max: v3(&q.v_max),
                                mu: q.mu,
                                fz_min: q.fz_min,
                                fz_max: q.fz_max,
                                tau_z_max: q.tau_z_max,
                                cop_min: q.cop_min,
                                cop_max: q.cop_max,
                            },
                        )
                    })
                    .collect::<BTreeMap<_, _>>(),
            },
            planner: PlannerJson {
                dt: p.dt,
                t_min: p.t_min,
                t_max: p.t_max,
                w_div_max: p.w_div_max,
                i_max: p.i_max,
                q_diag: p.q_diag,
                candidates: p.candidates,
                elites: p.elites,
                mutation: p.mutation,
                improve: p.improve && scenario.fixed_durations.is_none(),
                improve_order: p.improve_order.name().into(),
                margin: p.margin,
            },
            stances: scenario
                .stances
                .iter()
                .zip(&scenario.vrps)
                .enumerate()
                .map(|(i, (s, v))| StanceJson {
                    contacts: s
                        .contacts
                        .iter()
                        .map(|c| ContactJson {
                            name: c.name.clone(),
                            limb: c.limb.name().into(),
                            position: v3(&c.position),
                            rotation: row_major(&c.rotation),
                        })
                        .collect(),
                    vrp: v3(v),
                    vrp_auto: scenario.vrp_auto.get(i).copied().unwrap_or(false),
                    static_margin: scenario.static_margins.get(i).copied().flatten(),
                })
                .collect(),
            x0: v3(&scenario.x0),
            xi_end: v3(&scenario.xi_end),
            b,
            segments: segments
                .iter()
                .enumerate()
                .map(|(j, s)| SegmentJson {
                    duration: s.duration,
                    start_time: match &traj {
                        Some(traj) => traj.segment_start_time(j),
                        None => segments[..j].iter().map(|s| s.duration).sum(),
                    },
                    vrp_start: v3(&s.vrp_start),
                    vrp_end: v3(&s.vrp_end),
                })
                .collect(),
            transitions: self.transitions.clone(),
            swings: timeline
                .swings()
                .map(|(limb, from, to, s)| SwingJson {
                    limb: limb.name().into(),
                    from: from.clone(),
                    to: to.clone(),
                    t_start: s.t_start,
                    t_end: s.t_end,
                    min_duration: s.min_duration,
                    points: s.points.iter().map(v3).collect(),
                    piece_durations: s.piece_durations.clone(),
                })
                .collect(),
            initial_durations: self.initial_durations.clone(),
            initial_total: self.initial_durations.iter().sum(),
            total: self.total,
            timing: TimingJson {
                initial_s: self.initial_s,
                improve_s: self.improve_s,
                margins_s: self.margins.as_ref().map(|m| m.seconds),
            },
            qp_count: self.qp_count,
            search: SearchJson {
                iterations: self.iterations,
                evaluations: self.evaluations,
                improve_checks: self.improve_checks,
            },
            samples,
            environment: scenario.environment.iter().map(env_json).collect(),
            min_margin: min_margin.map(|m| m.0),
            min_margin_time: min_margin.map(|m| m.1),
        }
    }
}

fn env_json(o: &crate::scenario::EnvObject) -> EnvObjectJson {
    use crate::scenario::EnvObject;
    match o {
        EnvObject::Ground { height } => EnvObjectJson::Ground { height: *height },
        EnvObject::Box {
            name,
            center,
            size,
            rotation: r,
        } => EnvObjectJson::Box {
            name: name.clone(),
            center: v3(center),
            size: v3(size),
            rotation: row_major(r),
        },
        EnvObject::Sphere {
            name,
            center,
            radius,
        } => EnvObjectJson::Sphere {
            name: name.clone(),
            center: v3(center),
            radius: *radius,
        },
    }
}

/// The plan-file form of a failure.
pub fn failure_json(f: &Failure) -> FailureJson {
    let (joint, value, limit) = match f.constraint {
        Constraint::JointLimit {
            joint,
            value,
            limit,
        } => (Some(joint), Some(value), Some(limit)),
        Constraint::SwingSpeed {
            duration,
            min_duration,
        } => (None, Some(duration), Some(min_duration)),
        Constraint::Wrench { w_div, w_div_max } => (None, Some(w_div), Some(w_div_max)),
        Constraint::Transition | Constraint::NonFinite { .. } => (None, None, None),
    };
    FailureJson {
        time: f.time,
        stance: f.stance,
        limb: f.limb.map(|l| l.name().into()),
        constraint: f.constraint.kind().into(),
        joint: joint.map(|j: Joint| j.name().into()),
        value,
        limit,
        message: f.to_string(),
    }
}

/// A rotation matrix as its nine entries, row by row (the plan file's layout).
fn row_major(r: &nalgebra::Matrix3<f64>) -> [f64; 9] {
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
    ]
}
