//! Feasibility of one candidate plan: Algorithm 1 for every transition, then the kinematic
//! (Sec. V-B) and dynamic (Sec. V-C) checks at every sample t_k = k Δt.

use mcdcm_dcm::{DcmError, DcmState, SegmentSpec, Trajectory};
use mcdcm_robot::{Contact, LIMB_COUNT, Limb, LimitCheck, RobotModel, inverse_kinematics};
use mcdcm_wrench::{
    ContactLimits, MAX_CONTACTS, SolveStatus, WrenchContact, WrenchProblem, WrenchSolver,
};

use nalgebra::{Vector2, Vector3, Vector6};

use crate::certificate::{Resultant, SparseRows, corrected_certificate, divergence_lower_bound};
use crate::check_stats::CheckStats;
use crate::failure::{Constraint, Failure};
use crate::margin::{corner_offsets, q_norm_sq, shifted_wrench};
use crate::planner::SolverKind;
use crate::scenario::Scenario;
use crate::timeline::Timeline;

/// How much of a candidate to check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Check every sample and count the infeasible ones (the search's distance measure).
    Count,
    /// Stop at the first infeasibility (Algorithm 2 only needs the verdict).
    Decide,
}

/// The verdict on one candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Whether every check passed.
    pub feasible: bool,
    /// Number of infeasible samples (exact in [`Mode::Count`]; ≥ 1 when infeasible otherwise).
    pub infeasible_samples: usize,
    /// The earliest failure found (in [`Mode::Decide`], the first one found).
    pub failure: Option<Failure>,
    /// Transition times t_{σi→σi+1} (s); for a failed transition, the middle of its segment.
    pub transitions: Vec<f64>,
    /// Total duration (s).
    pub total: f64,
}

/// One candidate checked by a [`Checker`] while recording ([`Checker::start_log`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its segment durations (s).
    pub durations: Vec<f64>,
    /// How much of it was checked.
    pub mode: Mode,
    /// The verdict.
    pub evaluation: Evaluation,
}

/// Checks candidate plans of one scenario. Holds one solver per stance (so each keeps its own
/// warm start), the per-stance contact data and the trajectory storage, so repeated checks
/// reuse them.
///
/// With the fast path ([`Checker::set_fast`], on for the active-set solver) two savings apply
/// that keep every decision:
/// - **Certificate.** The last optimal wrenches w̃ found for a stance satisfy that stance's
///   constraints, so at a new sample ‖w_div*‖_Q ≤ ‖G w̃ − w_d‖_Q for the optimum w*; and
///   ‖·‖₂ ≤ ‖·‖_Q / √λ_min(Q). When ‖G w̃ − w_d‖²_Q ≤ λ_min(Q) w²_div,max the sample is
///   feasible without a QP. Otherwise the QP decides.
/// - **Newton certificate.** When no known distribution certifies the sample, the solver of
///   the (stance, corner) is asked for one ([`WrenchSolver::certify`]): the active-set solver
///   takes one Newton step from its last optimum on that optimum's active set S with the
///   factorisation it already holds (no solve); the step holds the rows of S, every other row
///   is checked, so its divergence bounds the optimum's like any certificate. Along a
///   trajectory S changes rarely, so this replaces most QPs (step_over, default margin:
///   101 920 QPs → 6 164, every decision the same).
/// - **Interpolated blocks.** After a sample found feasible at every corner, the sample e = k + L
///   further on in the same stance is checked; if it is feasible too, every sample between
///   them is tried with the convex combination of the two distributions that decided the ends
///   (feasible for the stance's rows, which are convex), whose divergence needs only their
///   resultants ([`crate::certificate::Resultant`]): a dozen multiply-adds per sample and
///   corner instead of a certificate search. L adapts (doubles after a certified block, halves
///   after one that is not, 2 ≤ L ≤ 128); a sample no block certifies is checked on its own,
///   and an infeasible end sends the check back to k + 1, so the first infeasible sample is the
///   one the plain order finds (step_over, default margin: 93 % of the corner verdicts).
/// - **Dual refutation of trials.** A trial of Algorithm 1 (same transition, same bisection
///   step, same side) whose QP failed in the previous candidate is first tried with that QP's
///   dual direction y = −Q w_div: the closed-form bound of
///   [`crate::certificate::divergence_lower_bound`] on ‖w_div‖_Q, when it exceeds the
///   criterion, decides the trial infeasible without a QP; the trial's distributions of the
///   previous candidate are certificates as well, and its failing corner is checked first.
/// - **Last failure first.** In [`Mode::Decide`], the sample whose wrench failed in the previous
///   rejected candidate is checked before the others.
///
/// With a robustness margin h > 0 (`planner.margin`, [`crate::margin`]) every wrench check
/// (each sample, each trial of Algorithm 1) is made at the four corners δ = (±h, ±h) of the
/// square of VRP offsets, with the shifted reference wrench w_d(δ) and the corner criterion
/// ‖w_div‖²_Q ≤ λ_min(Q) w²_div,max; the first failing corner ends the check. Each (stance,
/// corner) has its own solver (warm start) and last optimum, each (sample, corner) its last
/// optimum; a corner's certificates are those two and the optimum just found at another corner
/// of the same sample, each plain and corrected; the certificate bound is then exactly the
/// corner criterion; then the Newton certificate of the corner's solver. The stance's last
/// optimum is tried first (plain, then corrected), then the sample's, then the other
/// corner's: the order decides which certificate is found, never whether one is, so the same
/// corners reach a QP in any order ([`crate::certificate`]). How every check was decided is counted per stance
/// ([`Checker::stats`], [`crate::check_stats`]). The sample and corner that failed last are checked first. With h = 0 the
/// check is the plain one at δ = 0, as before the margin existed.
pub struct Checker<'s> {
    scenario: &'s Scenario,
    solvers: Vec<Box<dyn WrenchSolver>>,
    stance_contacts: Vec<Vec<WrenchContact>>,
    segments: Vec<SegmentSpec>,
    trajectory: Option<Trajectory>,
    qp_count: u64,
    certified: u64,
    stats: CheckStats,
    log: Option<Vec<Candidate>>,
    fast: bool,
    last_wrenches: Vec<Option<Known>>,
    /// Optimal wrenches last found at each sample index, with their stance: the previous
    /// candidate's state at the same sample is usually close, so they make good certificates.
    sample_wrenches: Vec<Option<(usize, Known)>>,
    /// The distributions that decided each trial of Algorithm 1 of the previous candidate,
    /// per (transition, step of the bisection, side): while the transition's segment keeps its
    /// duration the bisection visits the same offsets into it, at nearly the same states.
    trial_wrenches: Vec<Option<(usize, Known)>>,
    /// Per trial of Algorithm 1 and corner: the dual direction y = −Q w_div of the QP that
    /// failed there in the previous candidate, and per trial the corner that failed: the
    /// bound of [`divergence_lower_bound`] then refutes the same trial without a QP.
    trial_dirs: Vec<Option<Vector6<f64>>>,
    trial_failed_corner: Vec<usize>,
    /// Per corner, the resultant of the distribution that decided the last feasible verdict
    /// of [`Checker::corner_feasible`] (`None` after an infeasible one): the ends of an
    /// interpolated block.
    found: [Option<Resultant>; 4],
    /// Samples spanned by the next interpolated block tried (adapted: doubled after a block
    /// that certifies, halved after one that does not).
    block_len: usize,
    /// The sample and VRP-offset corner that failed the previous rejected candidate.
    last_failed_sample: Option<(usize, usize)>,
    /// The VRP offsets δ checked at every sample: δ = 0 alone without a margin, else the four
    /// corners of the square ([`crate::margin`]). Solvers, last wrenches and sample wrenches
    /// are kept per (stance, corner) and (sample, corner).
    corners: Vec<Vector2<f64>>,
    /// Whether a sample's verdict is the corner criterion ‖w_div‖²_Q ≤ λ_min(Q) w²_div,max
    /// (margin > 0) rather than the plain |w_div| ≤ w_div,max (margin 0).
    corner_criterion: bool,
    q_min: f64,
    q_max: f64,
    limit_checks: [LimitCheck; LIMB_COUNT],
    /// The 12 rows A_k w_k ≤ b_k of each contact of each stance.
    stance_rows: Vec<Vec<SparseRows>>,
    states: Vec<DcmState>,
    infeasible: Vec<bool>,
}

/// A constraint-satisfying distribution kept as a certificate, with its resultant.
#[derive(Debug, Clone, Copy)]
struct Known {
    wrenches: [Vector6<f64>; MAX_CONTACTS],
    resultant: Resultant,
}

impl Known {
    fn new(contacts: &[WrenchContact], wrenches: [Vector6<f64>; MAX_CONTACTS]) -> Self {
        Known {
            resultant: Resultant::of(contacts, &wrenches),
            wrenches,
        }
    }
}

/// Where the previous candidate's distribution for a check is kept: at a sample index, or at
/// a trial of Algorithm 1 ((transition · [`TRIAL_STEPS`] + step) · 2 + side).
#[derive(Debug, Clone, Copy)]
enum Memo {
    Sample(usize),
    Trial(usize),
}

/// Relative slack by which a dual lower bound must exceed the criterion to refute a trial:
/// far above the rounding of the bound (a few ulps of wrenches ≤ 10³ N), far below any
/// divergence that decides.
const REFUTATION_SLACK: f64 = 1e-9;

/// Steps of each bisection of Algorithm 1 whose distributions are kept.
const TRIAL_STEPS: usize = 32;

/// Samples spanned by the first interpolated block a checker tries.
const BLOCK_START: usize = 8;
/// A certified block is followed by one twice as long when its largest ‖w_div‖²_Q was below
/// this fraction of the criterion's bound: the interpolation error grows about as L², its
/// square as L⁴, so a block twice as long stays within the bound when this one used less than
/// a sixteenth of it.
const BLOCK_GROWTH_BELOW: f64 = 1.0 / 16.0;
/// The longest interpolated block (samples).
const BLOCK_MAX: usize = 128;

/// The segments of a candidate plan of `scenario` with durations `durations`: the VRP plan of
/// [`vrp_segments`] with the first segment's start VRP solved so that the plan starts at rest,
/// ξ_d(0) = x_0 and ẋ_d(0) = 0 ([`mcdcm_dcm::start_vrp`]). Every plan of the planner, the plan
/// file and the closed loop are built from these segments. On error (only for durations or
/// coefficients that are not finite) `out` holds the plain VRP plan.
pub fn plan_segments(
    scenario: &Scenario,
    durations: &[f64],
    out: &mut Vec<SegmentSpec>,
) -> Result<(), DcmError> {
    vrp_segments(&scenario.vrps, durations, out);
    mcdcm_dcm::solve_start_vrp(
        scenario.robot.time_constant(),
        scenario.x0,
        scenario.xi_end,
        out,
    )
}

/// The middle of every other segment from segment `first` (0-based): `first` = 0 gives the
/// fixed segments (stance σ_{i+1} alone), 1 the transition segments (s).
pub fn segment_midpoints(durations: &[f64], first: usize) -> Vec<f64> {
    let mut start = 0.0;
    let mut out = Vec::new();
    for (j, &d) in durations.iter().enumerate() {
        if j % 2 == first % 2 {
            out.push(start + 0.5 * d);
        }
        start += d;
    }
    out
}

/// The VRP plan of Sec. V-D: ν_1, ν_1→ν_2, ν_2, …, ν_N (M = 2N − 1 segments), each stance's
/// VRP as given; [`plan_segments`] adds the start at rest.
pub fn vrp_segments(vrps: &[Vector3<f64>], durations: &[f64], out: &mut Vec<SegmentSpec>) {
    out.clear();
    for (j, &duration) in durations.iter().enumerate() {
        let (a, b) = if j % 2 == 0 {
            (j / 2, j / 2)
        } else {
            (j / 2, j / 2 + 1)
        };
        out.push(SegmentSpec {
            duration,
            vrp_start: vrps[a],
            vrp_end: vrps[b],
        });
    }
}

/// The contacts of every stance with their limits (Table I), as the wrench QP takes them.
pub fn stance_wrench_contacts(scenario: &Scenario) -> Vec<Vec<WrenchContact>> {
    crate::capture::mapped_stance_contacts(scenario, &|_, limits| limits)
}

/// One contact with its limb's limits (Table I), as the wrench QP takes it.
pub fn wrench_contact(robot: &RobotModel, c: &Contact) -> WrenchContact {
    let p = robot.limb(c.limb);
    WrenchContact {
        position: c.position,
        rotation: c.rotation,
        limits: ContactLimits {
            mu: p.mu,
            fz_min: p.fz_min,
            fz_max: p.fz_max,
            tau_z_max: p.tau_z_max,
            cop_min: p.cop_min,
            cop_max: p.cop_max,
        },
    }
}

/// The reference wrench at the CoM, w_d = (m ẍ_d − m g, 0) with g = (0, 0, −g) (Sec. V-C).
pub fn reference_wrench(mass: f64, gravity: f64, com_acc: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        mass * com_acc.x,
        mass * com_acc.y,
        mass * (com_acc.z + gravity),
        0.0,
        0.0,
        0.0,
    )
}

impl<'s> Checker<'s> {
    /// A checker for `scenario` solving its wrench QPs with solvers of `kind`; the fast path is
    /// on for [`SolverKind::ActiveSet`] and off for the clarabel reference.
    pub fn new(scenario: &'s Scenario, kind: SolverKind) -> Self {
        let stance_contacts = stance_wrench_contacts(scenario);
        let n = scenario.stances.len();
        let margin = scenario.params.margin;
        let corner_criterion = margin > 0.0;
        let corners: Vec<Vector2<f64>> = if corner_criterion {
            corner_offsets(margin).to_vec()
        } else {
            vec![Vector2::zeros()]
        };
        let per_stance = corners.len();
        let stance_rows = stance_contacts
            .iter()
            .map(|cs: &Vec<WrenchContact>| cs.iter().map(|c| SparseRows::new(&c.limits)).collect())
            .collect();
        Checker {
            scenario,
            solvers: (0..n * per_stance).map(|_| kind.make()).collect(),
            stance_rows,
            stance_contacts,
            segments: Vec::new(),
            trajectory: None,
            qp_count: 0,
            certified: 0,
            stats: CheckStats::new(n),
            log: None,
            fast: kind == SolverKind::ActiveSet,
            last_wrenches: vec![None; n * per_stance],
            sample_wrenches: Vec::new(),
            trial_wrenches: Vec::new(),
            trial_dirs: Vec::new(),
            trial_failed_corner: Vec::new(),
            found: [None; 4],
            block_len: BLOCK_START,
            last_failed_sample: None,
            corners,
            corner_criterion,
            q_min: scenario
                .params
                .q_diag
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min),
            q_max: scenario.params.q_diag.iter().copied().fold(0.0, f64::max),
            limit_checks: Limb::ALL.map(|l| LimitCheck::new(scenario.robot.limb(l))),

            states: Vec::new(),
            infeasible: Vec::new(),
        }
    }

    /// Turns the fast path (certificates, last failure first) on or off.
    pub fn set_fast(&mut self, fast: bool) {
        self.fast = fast;
    }

    /// Name of the wrench solver.
    pub fn solver_name(&self) -> &'static str {
        self.solvers[0].name()
    }

    /// Wrench QPs solved so far.
    pub fn qp_count(&self) -> u64 {
        self.qp_count
    }

    /// Samples found feasible by a certificate, without a QP, so far.
    pub fn certified_count(&self) -> u64 {
        self.certified
    }

    /// How the wrench checks so far were decided, per stance.
    pub fn stats(&self) -> &CheckStats {
        &self.stats
    }

    /// The trajectory of the last candidate set with [`Checker::set_durations`].
    pub fn trajectory(&self) -> &Trajectory {
        self.trajectory.as_ref().expect("set_durations was called")
    }

    /// Builds the reference trajectory for segment durations `durations` (M of them). On error
    /// (a duration or coefficient that is not finite, which the scenario's ranges rule out)
    /// the previous trajectory is kept.
    pub fn set_durations(&mut self, durations: &[f64]) -> Result<(), DcmError> {
        plan_segments(self.scenario, durations, &mut self.segments)?;
        let b = self.scenario.robot.time_constant();
        let (x0, xi_end) = (self.scenario.x0, self.scenario.xi_end);
        match &mut self.trajectory {
            Some(t) => t.rebuild(x0, xi_end, &self.segments),
            None => Trajectory::new(b, x0, xi_end, &self.segments).map(|t| {
                self.trajectory = Some(t);
            }),
        }
    }

    /// Decides the wrench of `stance` at the reference `state`; returns (feasible, |w_div|).
    /// With a margin (> 0) every corner of the square of VRP offsets is checked with the
    /// corner criterion ([`crate::margin`]) and |w_div| is ‖w_div‖_Q / √λ_min(Q) at the
    /// failing corner (the largest one found when all pass).
    pub fn wrench_feasible(&mut self, stance: usize, state: &DcmState) -> (bool, f64) {
        let (ok, w_div, _) = self.wrench_feasible_at(stance, state, None, 0);
        (ok, w_div)
    }

    /// The memo entry of `memo` at `corner` (the previous candidate's distribution there).
    fn memo_entry(&self, memo: Option<Memo>, corner: usize) -> Option<&(usize, Known)> {
        let n = self.corners.len();
        match memo? {
            Memo::Sample(k) => self.sample_wrenches.get(k * n + corner),
            Memo::Trial(t) => self.trial_wrenches.get(t * n + corner),
        }
        .and_then(|e| e.as_ref())
    }

    /// Stores `known` as the memo entry of `memo` at `corner`.
    fn set_memo(&mut self, memo: Memo, corner: usize, stance: usize, known: Known) {
        let n = self.corners.len();
        let (table, i) = match memo {
            Memo::Sample(k) => (&mut self.sample_wrenches, k * n + corner),
            Memo::Trial(t) => (&mut self.trial_wrenches, t * n + corner),
        };
        if table.len() <= i {
            table.resize(i + 1, None);
        }
        table[i] = Some((stance, known));
    }

    /// [`Checker::wrench_feasible`] at the sample or trial `sample`, whose last optima, if any,
    /// are tried as certificates too, starting with corner `first`. Returns (feasible,
    /// |w_div|, failing corner).
    fn wrench_feasible_at(
        &mut self,
        stance: usize,
        state: &DcmState,
        sample: Option<Memo>,
        first: usize,
    ) -> (bool, f64, usize) {
        let robot = &self.scenario.robot;
        let w_d = reference_wrench(robot.mass, robot.gravity, &state.com_acc);
        let n = self.corners.len();
        self.stats.stances[stance].checks += 1;
        if n == 1 {
            let (ok, w_div) = self.corner_feasible(stance, 0, state, w_d, sample, None);
            self.stats.stances[stance].rejected += u64::from(!ok);
            return (ok, w_div, 0);
        }
        let b = robot.time_constant();
        let mass = robot.mass;
        let mut worst: f64 = 0.0;
        let mut found: Option<Known> = None;
        for i in 0..n {
            let c = (first + i) % n;
            let w_c = shifted_wrench(&w_d, mass, b, &self.corners[c]);
            let before = self.qp_count;
            let (ok, w_div) = self.corner_feasible(stance, c, state, w_c, sample, found.as_ref());
            if !ok {
                self.stats.stances[stance].rejected += 1;
                return (false, w_div, c);
            }
            if self.fast && self.qp_count > before {
                found = self.last_wrenches[stance * n + c];
            }
            worst = worst.max(w_div);
        }
        (true, worst, first)
    }

    /// The verdict at one corner `corner` of the VRP offsets (the only one, δ = 0, without a
    /// margin) with the shifted reference wrench `w_d`: certificates first (the same sample's
    /// optimum of the previous candidate, the stance's last optimum at this corner, `extra`:
    /// an optimum just found at another corner of the same sample), then a QP.
    fn corner_feasible(
        &mut self,
        stance: usize,
        corner: usize,
        state: &DcmState,
        w_d: Vector6<f64>,
        sample: Option<Memo>,
        extra: Option<&Known>,
    ) -> (bool, f64) {
        let n = self.corners.len();
        let slot = stance * n + corner;
        let problem = WrenchProblem {
            contacts: &self.stance_contacts[stance],
            com: state.com,
            w_d,
            q_diag: self.scenario.params.q_diag,
        };
        let w_div_max = self.scenario.params.w_div_max;
        let limit = self.q_min * w_div_max * w_div_max;
        self.stats.stances[stance].corners += 1;
        self.found[corner] = None;
        let trial = match sample {
            Some(Memo::Trial(t)) if self.fast => Some(t * n + corner),
            _ => None,
        };
        if let Some(y) = trial.and_then(|i| self.trial_dirs.get(i).copied().flatten()) {
            // The previous candidate's failure here, as a dual certificate: a lower bound on
            // ‖w_div‖_Q that exceeds the criterion decides the trial infeasible.
            let q = &problem.q_diag;
            let lb = divergence_lower_bound(problem.contacts, &problem.com, &problem.w_d, &y, q);
            let bound = if self.corner_criterion {
                limit.sqrt()
            } else {
                // ‖·‖₂ ≥ ‖·‖_Q / √λ_max(Q): the plain criterion |w_div| ≤ w_div,max.
                w_div_max * self.q_max.sqrt()
            };
            if lb > bound * (1.0 + REFUTATION_SLACK) {
                self.stats.stances[stance].refuted += 1;
                return (false, lb / self.q_min.sqrt());
            }
        }
        if self.fast {
            // Kinds (as counted in the stats): 1 the stance's last optimum at this corner, 0 the
            // same sample's optimum of the previous candidate, 2 another corner's optimum of
            // this sample; each plain, then corrected. The last optimum is the likeliest, so it
            // is tried first, and the sample's (a load from a large table) only when it fails;
            // the order changes which certificate is found, never whether one is (so never
            // whether a QP is solved).
            let rows = &self.stance_rows[stance];
            let q = &problem.q_diag;
            let mut verdict = None;
            let mut corrected = [Vector6::zeros(); MAX_CONTACTS];
            for kind in [1, 0, 2] {
                let w = match kind {
                    1 => self.last_wrenches[slot].as_ref(),
                    0 => self
                        .memo_entry(sample, corner)
                        .filter(|(s, _)| *s == stance)
                        .map(|(_, w)| w),
                    _ => extra,
                };
                let Some(known) = w else { continue };
                let d = known.resultant.divergence(&problem.com, &problem.w_d);
                let d_q = q_norm_sq(q, &d);
                if d_q <= limit {
                    verdict = Some((d_q, known.resultant));
                    self.stats.stances[stance].plain[kind] += 1;
                    break;
                }
                let c = corrected_certificate(
                    problem.contacts,
                    rows,
                    &problem.com,
                    &known.wrenches,
                    &d,
                    &mut corrected,
                );
                if let Some(b_q) = c.map(|b| q_norm_sq(q, &b)).filter(|&b_q| b_q <= limit) {
                    // The corrected distribution meets this sample's reference: the next
                    // sample's plain certificate starts from it.
                    let k = Known::new(problem.contacts, corrected);
                    verdict = Some((b_q, k.resultant));
                    self.stats.stances[stance].corrected[kind] += 1;
                    self.last_wrenches[slot] = Some(k);
                    break;
                }
            }
            if verdict.is_none() {
                // A Newton step of this corner's solver from its last optimum on its active
                // set: constraint-satisfying, so its divergence is a certificate too.
                if let Some(sol) = self.solvers[slot].certify(&problem) {
                    let d_q = q_norm_sq(q, &sol.w_div);
                    if d_q <= limit {
                        let k = Known::new(problem.contacts, sol.wrenches);
                        verdict = Some((d_q, k.resultant));
                        self.stats.stances[stance].newton += 1;
                        self.last_wrenches[slot] = Some(k);
                    }
                }
            }
            if let Some((d_q, resultant)) = verdict {
                self.certified += 1;
                if let (Some(m @ Memo::Trial(_)), Some(k)) = (sample, self.last_wrenches[slot]) {
                    self.set_memo(m, corner, stance, k);
                }
                self.found[corner] = Some(resultant);
                // An upper bound of |w_div*| (and of ‖w_div*‖_Q / √λ_min(Q)).
                return (true, (d_q / self.q_min).sqrt());
            }
        }
        self.qp_count += 1;
        let sol = self.solvers[slot].solve(&problem);
        let st = &mut self.stats.stances[stance];
        st.qps += 1;
        st.qps_reused += u64::from(self.solvers[slot].last_reused());
        let known = (self.fast && sol.status == SolveStatus::Solved)
            .then(|| Known::new(problem.contacts, sol.wrenches));
        let verdict = if self.corner_criterion {
            let d_q = q_norm_sq(&problem.q_diag, &sol.w_div);
            (
                sol.status == SolveStatus::Solved && d_q <= limit,
                (d_q / self.q_min).sqrt(),
            )
        } else {
            (sol.is_feasible(w_div_max), sol.w_div_norm())
        };
        if let Some(known) = known {
            self.last_wrenches[slot] = Some(known);
            if let Some(m) = sample {
                self.set_memo(m, corner, stance, known);
            }
        }
        if let Some(i) = trial {
            let q_diag = self.scenario.params.q_diag;
            if self.trial_dirs.len() <= i {
                self.trial_dirs.resize(i + 1, None);
            }
            // y = Q (w_d − G w*) = −Q w_div: the optimal dual direction of this QP.
            self.trial_dirs[i] = (!verdict.0 && sol.status == SolveStatus::Solved)
                .then(|| -Vector6::from_fn(|r, _| q_diag[r] * sol.w_div[r]));
        }
        self.stats.stances[stance].qps_failed += u64::from(!verdict.0);
        if verdict.0 {
            self.found[corner] = known.map(|k| k.resultant);
        }
        verdict
    }

    /// Algorithm 1: the contact transition time t_{σi→σi+1} in the transition segment
    /// ν_i → ν_{i+1} (segment 2i + 1), or `None` when there is none.
    pub fn transition_time(&mut self, i: usize) -> Option<f64> {
        let traj = self.trajectory.as_ref().expect("set_durations was called");
        let j = 2 * i + 1;
        let mut t_min = traj.segment_start_time(j); // line 1
        let mut t_max = t_min + traj.segment(j).duration(); // line 2
        let dt = self.scenario.params.dt;
        let mut step = 0;
        loop {
            let t_c = 0.5 * (t_min + t_max); // line 4
            let state = self.trajectory().eval(t_c); // line 5
            let slot =
                |side: usize| (step < TRIAL_STEPS).then_some((i * TRIAL_STEPS + step) * 2 + side);
            let a = self.trial_feasible(i, &state, slot(0)); // lines 6-8
            let b = self.trial_feasible(i + 1, &state, slot(1));
            step += 1;
            match (a, b) {
                (true, true) => return Some(t_c), // line 9
                (false, true) => t_max = t_c,     // line 11
                (true, false) => t_min = t_c,     // line 13
                (false, false) => return None,    // line 15
            }
            if t_max - t_min < dt {
                return None; // line 17: the interval closed without a common time
            }
        }
    }

    /// One trial of Algorithm 1: the wrench of `stance` at `state`, with the memo `slot` of
    /// this (transition, step, side), starting with the corner that failed there last.
    fn trial_feasible(&mut self, stance: usize, state: &DcmState, slot: Option<usize>) -> bool {
        let first = slot
            .and_then(|t| self.trial_failed_corner.get(t).copied())
            .unwrap_or(0);
        let (ok, _, corner) = self.wrench_feasible_at(stance, state, slot.map(Memo::Trial), first);
        if let (Some(t), false) = (slot, ok) {
            if self.trial_failed_corner.len() <= t {
                self.trial_failed_corner.resize(t + 1, 0);
            }
            self.trial_failed_corner[t] = corner;
        }
        ok
    }

    /// Checks the candidate with segment durations `durations`.
    pub fn evaluate(&mut self, durations: &[f64], mode: Mode) -> Evaluation {
        let e = self.evaluate_unlogged(durations, mode);
        if let Some(log) = &mut self.log {
            log.push(Candidate {
                durations: durations.to_vec(),
                mode,
                evaluation: e.clone(),
            });
        }
        e
    }

    /// Starts (or restarts) recording every candidate [`Checker::evaluate`] checks.
    pub fn start_log(&mut self) {
        self.log = Some(Vec::new());
    }

    /// The candidates recorded since [`Checker::start_log`] (empty when not recording).
    pub fn take_log(&mut self) -> Vec<Candidate> {
        self.log.take().unwrap_or_default()
    }

    fn evaluate_unlogged(&mut self, durations: &[f64], mode: Mode) -> Evaluation {
        if let Err(e) = self.set_durations(durations) {
            let f = Failure {
                time: 0.0,
                stance: 0,
                limb: None,
                constraint: Constraint::NonFinite {
                    what: dcm_error_what(&e),
                },
            };
            // Transitions in the middle of their segments, as for a failed transition.
            let transitions = segment_midpoints(durations, 1);
            return self.infeasible(f, transitions, durations.iter().sum());
        }
        let mut states = std::mem::take(&mut self.states);
        let mut infeasible = std::mem::take(&mut self.infeasible);
        let e = self.evaluate_with(mode, &mut states, &mut infeasible);
        self.states = states;
        self.infeasible = infeasible;
        e
    }

    /// [`Checker::evaluate`] with scratch storage for the sample states and verdicts.
    fn evaluate_with(
        &mut self,
        mode: Mode,
        states: &mut Vec<DcmState>,
        infeasible: &mut Vec<bool>,
    ) -> Evaluation {
        let scenario = self.scenario;
        let n = scenario.stance_count();
        let total = self.trajectory().duration();
        let dt = scenario.params.dt;
        let n_samples = (total / dt + 1e-9).floor() as usize + 1;
        let sample_time = |k: usize| k as f64 * dt;

        let mut failure: Option<Failure> = None;
        infeasible.clear();
        infeasible.resize(n_samples, false);
        states.clear();
        {
            let traj = self.trajectory();
            states.extend((0..n_samples).map(|k| traj.eval(sample_time(k))));
        }
        let note = |failure: &mut Option<Failure>, f: Failure| {
            if failure.is_none_or(|g| f.time < g.time) {
                *failure = Some(f);
            }
        };

        // Transitions (Algorithm 1 for each i).
        let mut transitions = Vec::with_capacity(n.saturating_sub(1));
        for i in 0..n.saturating_sub(1) {
            let j = 2 * i + 1;
            let start = self.trajectory().segment_start_time(j);
            let end = start + self.trajectory().segment(j).duration();
            match self.transition_time(i) {
                Some(t) => transitions.push(t),
                None => {
                    let f = Failure {
                        time: start,
                        stance: i,
                        limb: None,
                        constraint: Constraint::Transition,
                    };
                    if mode == Mode::Decide {
                        return Evaluation {
                            feasible: false,
                            infeasible_samples: 1,
                            failure: Some(f),
                            transitions: vec![],
                            total,
                        };
                    }
                    note(&mut failure, f);
                    for (k, bad) in infeasible.iter_mut().enumerate() {
                        let t = sample_time(k);
                        *bad |= t >= start && t <= end;
                    }
                    transitions.push(0.5 * (start + end));
                }
            }
        }

        let timeline = Timeline::build(scenario, &transitions, total);

        // Swing speed limits (Sec. V-B, T_c,min).
        for (limb, _, _, swing) in timeline.swings() {
            if !swing.respects_speed_limit() {
                let stance = transitions.iter().filter(|&&t| t <= swing.t_start).count();
                let f = Failure {
                    time: swing.t_start,
                    stance,
                    limb: Some(limb),
                    constraint: Constraint::SwingSpeed {
                        duration: swing.t_end - swing.t_start,
                        min_duration: swing.min_duration,
                    },
                };
                if mode == Mode::Decide {
                    return self.infeasible(f, transitions, total);
                }
                note(&mut failure, f);
                for (k, bad) in infeasible.iter_mut().enumerate() {
                    let t = sample_time(k);
                    *bad |= t >= swing.t_start && t <= swing.t_end;
                }
            }
        }

        // Kinematics at every sample, cheap, before any QP.
        let mut stance = 0;
        for k in 0..n_samples {
            let t = sample_time(k);
            while stance < transitions.len() && t >= transitions[stance] {
                stance += 1;
            }
            let com = states[k].com;
            for limb in Limb::ALL {
                let Some(p) = timeline.reference(limb, t) else {
                    continue;
                };
                if self.limit_checks[limb.index()].reaches(&com, &p) {
                    continue;
                }
                let params = scenario.robot.limb(limb);
                if let Some(v) = inverse_kinematics(&com, params, &p).violation(params) {
                    let f = Failure {
                        time: t,
                        stance,
                        limb: Some(limb),
                        constraint: Constraint::JointLimit {
                            joint: v.joint,
                            value: v.value,
                            limit: v.limit,
                        },
                    };
                    if mode == Mode::Decide {
                        return self.infeasible(f, transitions, total);
                    }
                    note(&mut failure, f);
                    infeasible[k] = true;
                    break;
                }
            }
        }

        let w_div_max = scenario.params.w_div_max;
        let stance_at = |t: f64| transitions.iter().filter(|&&tr| t >= tr).count();

        // The sample that failed the previous rejected candidate, first.
        if mode == Mode::Decide && self.fast {
            if let Some((k, corner)) = self.last_failed_sample.filter(|&(k, _)| k < n_samples) {
                let t = sample_time(k);
                let stance = stance_at(t);
                let state = states[k];
                let (ok, w_div, corner) =
                    self.wrench_feasible_at(stance, &state, Some(Memo::Sample(k)), corner);
                if !ok {
                    self.last_failed_sample = Some((k, corner));
                    let constraint = Constraint::Wrench { w_div, w_div_max };
                    let f = Failure {
                        time: t,
                        stance,
                        limb: None,
                        constraint,
                    };
                    return self.infeasible(f, transitions, total);
                }
            }
        }

        // Dynamics at every sample not already known to be infeasible. With the fast path, each
        // sample found feasible starts interpolated blocks over the next samples of its stance
        // ([`Checker::extend_blocks`]); a sample they do not certify is checked on its own.
        let mut stance = 0;
        let mut k = 0;
        let mut run_end = 0;
        while k < n_samples {
            let t = sample_time(k);
            while stance < transitions.len() && t >= transitions[stance] {
                stance += 1;
            }
            if infeasible[k] {
                k += 1;
                continue;
            }
            if k >= run_end || k == 0 {
                // The last sample of this stance.
                run_end = n_samples - 1;
                if let Some(&tr) = transitions.get(stance) {
                    run_end = k;
                    while run_end + 1 < n_samples && sample_time(run_end + 1) < tr {
                        run_end += 1;
                    }
                }
            }
            let state = &states[k];
            let first = self.last_failed_sample.map_or(0, |(_, c)| c);
            let (ok, w_div, corner) =
                self.wrench_feasible_at(stance, state, Some(Memo::Sample(k)), first);
            if !ok {
                let f = Failure {
                    time: t,
                    stance,
                    limb: None,
                    constraint: Constraint::Wrench { w_div, w_div_max },
                };
                if mode == Mode::Decide {
                    self.last_failed_sample = Some((k, corner));
                    return self.infeasible(f, transitions, total);
                }
                note(&mut failure, f);
                infeasible[k] = true;
            } else if self.fast {
                k = self.extend_blocks(k, stance, run_end, states, infeasible);
            }
            k += 1;
        }

        let count = infeasible.iter().filter(|&&b| b).count();
        Evaluation {
            feasible: failure.is_none(),
            infeasible_samples: if failure.is_some() { count.max(1) } else { 0 },
            failure,
            transitions,
            total,
        }
    }

    /// Interpolated blocks after sample `k` of `stance`, just found feasible at every corner.
    ///
    /// Let w_a be the distribution that decided corner c at sample a = k ([`Checker::found`])
    /// and try e = a + L (L adapted, at most the stance's last sample `run_end`): when sample e
    /// is feasible at every corner, with distributions w_e, each sample j of a < j < e has the
    /// candidate w_j = (1 − θ) w_a + θ w_e, θ = (j − a)/(e − a). It meets the stance's rows
    /// (they are convex and both ends meet them), so if its divergence passes the corner
    /// criterion ‖G w_j − w_d,c(j)‖²_Q ≤ λ_min(Q) w²_div,max, sample j is feasible at corner c
    /// exactly as by any certificate. The divergence needs only the resultants
    /// ([`Resultant::lerp`], [`Resultant::divergence`]): a dozen multiply-adds per sample and
    /// corner. A block whose interior all passes is certified and e becomes the next a, L
    /// doubles; otherwise L halves and the block is tried again, down to two samples, after
    /// which the caller checks sample a + 1 on its own. When e itself is infeasible the caller
    /// goes on from a + 1 as well, so the first infeasible sample is the one the plain order
    /// finds. Returns the last sample certified (`k` when no block was).
    fn extend_blocks(
        &mut self,
        mut k: usize,
        stance: usize,
        run_end: usize,
        states: &[DcmState],
        infeasible: &[bool],
    ) -> usize {
        let n = self.corners.len();
        loop {
            let mut a = [Resultant::default(); 4];
            for c in 0..n {
                match self.found[c] {
                    Some(r) => a[c] = r,
                    None => return k,
                }
            }
            let mut len = self.block_len;
            loop {
                let e = (k + len).min(run_end);
                if e < k + 2 || infeasible[k + 1..=e].iter().any(|&b| b) {
                    return k;
                }
                let first = self.last_failed_sample.map_or(0, |(_, c)| c);
                let (ok, _, _) =
                    self.wrench_feasible_at(stance, &states[e], Some(Memo::Sample(e)), first);
                let mut b = [Resultant::default(); 4];
                let ends = ok && (0..n).all(|c| self.found[c].map(|r| b[c] = r).is_some());
                let interior = if ends {
                    self.interior_certified(&a, &b, k, e, states)
                } else {
                    None
                };
                if let Some(worst) = interior {
                    let inner = (e - k - 1) as u64;
                    let st = &mut self.stats.stances[stance];
                    st.checks += inner;
                    st.corners += inner * n as u64;
                    st.interpolated += inner * n as u64;
                    self.certified += inner * n as u64;
                    // L doubles only when the block left room for it.
                    if worst < BLOCK_GROWTH_BELOW {
                        self.block_len = (len * 2).min(BLOCK_MAX);
                    }
                    k = e;
                    break;
                }
                len /= 2;
                self.block_len = len.max(2);
                if !ok || len < 2 {
                    return k;
                }
            }
        }
    }

    /// Whether every sample strictly between `k` and `e` passes the corner criterion at every
    /// corner with the resultant interpolated between `a` (at k) and `b` (at e).
    fn interior_certified(
        &self,
        a: &[Resultant; 4],
        b: &[Resultant; 4],
        k: usize,
        e: usize,
        states: &[DcmState],
    ) -> Option<f64> {
        let robot = &self.scenario.robot;
        let (mass, tc) = (robot.mass, robot.time_constant());
        let q = &self.scenario.params.q_diag;
        let w_div_max = self.scenario.params.w_div_max;
        let limit = self.q_min * w_div_max * w_div_max;
        let span = (e - k) as f64;
        let mut worst: f64 = 0.0;
        for j in k + 1..e {
            let theta = (j - k) as f64 / span;
            let state = &states[j];
            let w_d = reference_wrench(mass, robot.gravity, &state.com_acc);
            for (c, delta) in self.corners.iter().enumerate() {
                let w_c = shifted_wrench(&w_d, mass, tc, delta);
                let d_q = q_norm_sq(q, &a[c].lerp(&b[c], theta).divergence(&state.com, &w_c));
                if d_q > limit {
                    return None;
                }
                worst = worst.max(d_q);
            }
        }
        Some(worst / limit)
    }

    fn infeasible(&self, f: Failure, transitions: Vec<f64>, total: f64) -> Evaluation {
        Evaluation {
            feasible: false,
            infeasible_samples: 1,
            failure: Some(f),
            transitions,
            total,
        }
    }
}

/// What a trajectory error was about, for [`Constraint::NonFinite`].
fn dcm_error_what(e: &DcmError) -> &'static str {
    match e {
        DcmError::NonFinite { what, .. } => what,
        _ => "reference trajectory",
    }
}
