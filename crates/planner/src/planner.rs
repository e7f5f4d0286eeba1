//! The whole planner of Sec. V-D: the randomized search, Algorithm 2, and the plan it yields.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use mcdcm_robot::{Joint, Limb};
use mcdcm_wrench::{ActiveSetSolver, ClarabelSolver, WrenchSolver};

use crate::check_stats::CheckStats;
use crate::checker::{Candidate, Checker, Evaluation, Mode, plan_segments};
use crate::failure::{Constraint, Failure};
use crate::improve::{ImproveReport, improve};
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
    /// Starts; the scenario's `planner.starts` when `None`.
    pub starts: Option<usize>,
    /// Threads the starts run on; the machine's cores (at most the starts) when `None`. The
    /// plan does not depend on it.
    pub threads: Option<usize>,
}

/// Progress of a planning run, for progress bars.
#[derive(Debug, Clone, Copy)]
pub enum Progress {
    /// The search finished an iteration: (iteration, I_max, fewest infeasible samples).
    Search(usize, usize, usize),
    /// Algorithm 2 finished segment j of M.
    Improve(usize, usize),
    /// A start of several finished: (starts done, starts, shortest feasible total so far (s)).
    Start(usize, usize, Option<f64>),
}

/// What one start of a planning run found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartSummary {
    /// Its seed.
    pub seed: u64,
    /// Whether its plan is feasible.
    pub feasible: bool,
    /// Total of the search's durations (s).
    pub initial_total: f64,
    /// Total after Algorithm 2 (s).
    pub total: f64,
    /// Candidates it recorded (0 unless the run records, [`plan_recorded`]); the record holds
    /// the starts' candidates one start after the other.
    pub recorded: usize,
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
    /// Time of the kept start's search phase (s).
    pub initial_s: f64,
    /// Time of the kept start's Algorithm 2 (s).
    pub improve_s: f64,
    /// Wall-clock time of the whole planning run, every start (s).
    pub wall_s: f64,
    /// QPs solved, over all starts.
    pub qp_count: u64,
    /// Wrench checks (samples, or corners of the margin's square) decided by a certificate,
    /// without a QP, over all starts.
    pub certified: u64,
    /// Search iterations of the kept start.
    pub iterations: usize,
    /// Candidates evaluated by the kept start's search.
    pub evaluations: usize,
    /// Candidates checked by the kept start's Algorithm 2.
    pub improve_checks: usize,
    /// Rounds of the kept start's Algorithm 2.
    pub improve_rounds: usize,
    /// Transfers kept by the kept start's Algorithm 2.
    pub transfers: usize,
    /// The seed asked for (the first start's): the one that reproduces this plan.
    pub seed: u64,
    /// The seed of the kept start ([`start_seed`]).
    pub kept_seed: u64,
    /// Every start, in order (one entry for fixed durations).
    pub starts: Vec<StartSummary>,
    /// Index of the kept start in [`PlanOutcome::starts`].
    pub kept_start: usize,
    /// Threads the starts ran on.
    pub threads: usize,
    /// Name of the wrench solver.
    pub solver: &'static str,
    /// The per-sample margins of the final plan ([`PlanOutcome::compute_margins`]), `None`
    /// until computed; never part of the planning time.
    pub margins: Option<SampleMargins>,
}

/// The seed of start `k` of a run asked for with `seed`: seed + k (wrapping). A run of n
/// starts from seed s therefore contains every start of the runs from seeds s … s + n − m with
/// m ≤ n starts, so a reference run with many starts is never beaten by a default run from a
/// seed it covers (`crate::best_known`). SplitMix64 mixes neighbouring seeds into unrelated
/// streams.
pub fn start_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add(k as u64)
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
///
/// With several starts ([`PlannerParams::starts`](crate::PlannerParams::starts)) start k
/// searches and improves from [`start_seed`]`(seed, k)` on its own checker, the starts spread
/// over the threads; the plan kept is the shortest feasible one, ties to the lowest k, or
/// start 0's when none is feasible. Each start depends only on its seed, so the plan is the
/// same bit for bit whatever the thread count, the order the starts finish in, or the load.
/// Counters and the record are those of all starts, in start order.
pub fn plan_recorded(
    scenario: &Scenario,
    options: &PlanOptions,
    record: bool,
    progress: &mut dyn FnMut(Progress),
) -> (PlanOutcome, CheckStats, Vec<Candidate>) {
    let wall = Instant::now();
    let base_seed = options.seed.unwrap_or(scenario.seed);
    let starts = if scenario.fixed_durations.is_some() {
        1
    } else {
        options.starts.unwrap_or(scenario.params.starts).max(1)
    };
    let threads = options
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, starts);
    let mut runs: Vec<Option<StartRun>> = (0..starts).map(|_| None).collect();
    if threads == 1 {
        for k in 0..starts {
            let seed = start_seed(base_seed, k);
            let run = if starts == 1 {
                plan_start(scenario, options.solver, seed, record, progress)
            } else {
                plan_start(scenario, options.solver, seed, record, &mut |_| {})
            };
            runs[k] = Some(run);
            if starts > 1 {
                progress(Progress::Start(k + 1, starts, shortest(&runs)));
            }
        }
    } else {
        let next = AtomicUsize::new(0);
        let (tx, rx) = mpsc::channel::<(usize, StartRun)>();
        std::thread::scope(|s| {
            for _ in 0..threads {
                let tx = tx.clone();
                let next = &next;
                s.spawn(move || {
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        if k >= starts {
                            break;
                        }
                        let seed = start_seed(base_seed, k);
                        let run = plan_start(scenario, options.solver, seed, record, &mut |_| {});
                        if tx.send((k, run)).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            for (done, (k, run)) in rx.iter().enumerate() {
                runs[k] = Some(run);
                progress(Progress::Start(done + 1, starts, shortest(&runs)));
            }
        });
    }
    let runs: Vec<StartRun> = runs
        .into_iter()
        .map(|r| r.expect("every start ran"))
        .collect();
    let kept = kept_start(&runs);
    let mut stats = CheckStats::new(scenario.stances.len());
    let mut log = Vec::new();
    let (mut qp_count, mut certified) = (0, 0);
    let summaries: Vec<StartSummary> = runs
        .iter()
        .map(|r| StartSummary {
            seed: r.outcome.seed,
            feasible: r.outcome.feasible,
            initial_total: r.outcome.initial_durations.iter().sum(),
            total: r.outcome.total,
            recorded: r.log.len(),
        })
        .collect();
    let mut outcome = None;
    for (k, mut r) in runs.into_iter().enumerate() {
        for (a, b) in stats.stances.iter_mut().zip(&r.stats.stances) {
            a.add(b);
        }
        qp_count += r.outcome.qp_count;
        certified += r.outcome.certified;
        log.append(&mut r.log);
        if k == kept {
            outcome = Some(r.outcome);
        }
    }
    let mut outcome = outcome.expect("the kept start exists");
    outcome.qp_count = qp_count;
    outcome.certified = certified;
    outcome.kept_seed = outcome.seed;
    outcome.seed = base_seed;
    outcome.starts = summaries;
    outcome.kept_start = kept;
    outcome.threads = threads;
    outcome.wall_s = wall.elapsed().as_secs_f64();
    (outcome, stats, log)
}

/// One start's outcome, counters and record.
struct StartRun {
    outcome: PlanOutcome,
    stats: CheckStats,
    log: Vec<Candidate>,
}

/// The shortest feasible total among the starts that finished.
fn shortest(runs: &[Option<StartRun>]) -> Option<f64> {
    runs.iter()
        .flatten()
        .filter(|r| r.outcome.feasible)
        .map(|r| r.outcome.total)
        .min_by(f64::total_cmp)
}

/// The start kept: the shortest feasible, ties to the lowest index; 0 when none is feasible.
fn kept_start(runs: &[StartRun]) -> usize {
    let mut kept: Option<usize> = None;
    for (k, r) in runs.iter().enumerate() {
        if r.outcome.feasible && kept.is_none_or(|b| r.outcome.total < runs[b].outcome.total) {
            kept = Some(k);
        }
    }
    kept.unwrap_or(0)
}

/// The search and Algorithm 2 from one seed.
fn plan_start(
    scenario: &Scenario,
    solver: SolverKind,
    seed: u64,
    record: bool,
    progress: &mut dyn FnMut(Progress),
) -> StartRun {
    let mut checker = Checker::new(scenario, solver);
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
    let mut report = ImproveReport::default();
    if search_eval.feasible && scenario.fixed_durations.is_none() && scenario.params.improve {
        report = improve(&mut checker, scenario, &mut durations, &mut |j, m| {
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
        wall_s: initial_s + improve_s,
        qp_count: checker.qp_count(),
        certified: checker.certified_count(),
        iterations,
        evaluations,
        improve_checks: report.checks,
        improve_rounds: report.rounds,
        transfers: report.transfers,
        seed,
        kept_seed: seed,
        starts: Vec::new(),
        kept_start: 0,
        threads: 1,
        solver: checker.solver_name(),
        margins: None,
    };
    StartRun {
        outcome,
        stats: checker.stats().clone(),
        log: checker.take_log(),
    }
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
    /// The outcome of a feasible plan known by its durations and transition times alone (a
    /// plan replayed, not planned here: no search, no timings, no counters).
    pub fn known(durations: Vec<f64>, transitions: Vec<f64>, total: f64, seed: u64) -> Self {
        PlanOutcome {
            feasible: true,
            failure: None,
            initial_durations: durations.clone(),
            durations,
            transitions,
            total,
            initial_s: 0.0,
            improve_s: 0.0,
            wall_s: 0.0,
            qp_count: 0,
            certified: 0,
            iterations: 0,
            evaluations: 0,
            improve_checks: 0,
            improve_rounds: 0,
            transfers: 0,
            seed,
            kept_seed: seed,
            starts: Vec::new(),
            kept_start: 0,
            threads: 1,
            solver: "active-set",
            margins: None,
        }
    }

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
                improve_mode: p.improve_mode.name().into(),
                // The starts run, or the scenario's setting for a plan known from elsewhere.
                starts: if self.starts.is_empty() {
                    p.starts
                } else {
                    self.starts.len()
                },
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
                wall_s: Some(self.wall_s),
                threads: Some(self.threads),
                margins_s: self.margins.as_ref().map(|m| m.seconds),
            },
            qp_count: self.qp_count,
            search: SearchJson {
                iterations: self.iterations,
                evaluations: self.evaluations,
                improve_checks: self.improve_checks,
                improve_rounds: self.improve_rounds,
                transfers: self.transfers,
                kept_seed: self.kept_seed,
                kept_start: self.kept_start,
                starts: self
                    .starts
                    .iter()
                    .map(|s| StartJson {
                        seed: s.seed,
                        feasible: s.feasible,
                        initial_total: s.initial_total,
                        total: s.total,
                    })
                    .collect(),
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
