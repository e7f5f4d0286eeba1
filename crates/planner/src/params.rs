//! Planner parameters (Table I) and the search settings of our own.

/// Parameters of the planner. Defaults are Table I of the paper, plus the settings of the
/// randomized search, which the paper leaves open.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerParams {
    /// Δt: sampling step of the feasibility checks and tolerance of the binary searches (s).
    pub dt: f64,
    /// T_min: shortest segment duration (s).
    pub t_min: f64,
    /// T_max: upper bound of the initial random durations (s).
    pub t_max: f64,
    /// w_div,max: largest acceptable |w_div| (N, N·m mixed, as in the paper).
    pub w_div_max: f64,
    /// I_max: iterations of the randomized search.
    pub i_max: usize,
    /// Diagonal of the QP weight Q.
    pub q_diag: [f64; 6],
    /// Candidates per iteration of the randomized search.
    pub candidates: usize,
    /// Candidates kept from one iteration to the next (the most promising ones).
    pub elites: usize,
    /// Relative size of the random adjustments of the search (log-normal standard deviation).
    pub mutation: f64,
    /// Whether to run Algorithm 2 after the search.
    pub improve: bool,
    /// The order in which Algorithm 2 visits the segments.
    pub improve_order: ImproveOrder,
    /// One pass of Algorithm 2, as in the paper, or rounds to a fixed point ([`crate::improve`]).
    pub improve_mode: ImproveMode,
    /// Starts of the search and improvement, each from its own seed; the shortest feasible
    /// plan is kept ([`crate::planner`]).
    pub starts: usize,
    /// Robustness margin (m): half-width of the square of VRP offsets (x, y) around ν_d under
    /// which every sample must stay feasible ([`crate::margin`]); 0 checks ν_d alone.
    pub margin: f64,
}

/// The default robustness margin (m), see [`PlannerParams::margin`]: the largest round value
/// for which step_over plans within 9 s and wall_lean (hand-fixed durations) stays feasible.
pub const DEFAULT_MARGIN: f64 = 0.02;

/// The default number of starts, see [`PlannerParams::starts`]: with the fixed point of
/// Algorithm 2 every seed 1…40 of the shipped scenarios lands within a few per cent of the best
/// known plan from one start; two use both cores of the reference machine.
pub const DEFAULT_STARTS: usize = 2;

/// Most starts a scenario may ask for.
pub const MAX_STARTS: usize = 1000;

/// How far Algorithm 2 goes ([`crate::improve`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImproveMode {
    /// One pass over the segments, as in the paper.
    Paper,
    /// Passes and transfers between neighbouring segments until a round gains less than Δt.
    #[default]
    FixedPoint,
}

impl ImproveMode {
    /// The name used in files: `paper` or `fixed_point`.
    pub fn name(self) -> &'static str {
        match self {
            ImproveMode::Paper => "paper",
            ImproveMode::FixedPoint => "fixed_point",
        }
    }
}

/// The order in which Algorithm 2 shortens the segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImproveOrder {
    /// j = 1 … M, as in the paper.
    #[default]
    Sequential,
    /// Longest initial duration first.
    LongestFirst,
}

impl ImproveOrder {
    /// The name used in files: `sequential` or `longest_first`.
    pub fn name(self) -> &'static str {
        match self {
            ImproveOrder::Sequential => "sequential",
            ImproveOrder::LongestFirst => "longest_first",
        }
    }
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            dt: 0.01,
            t_min: 0.2,
            t_max: 10.0,
            w_div_max: 1.0,
            i_max: 100,
            q_diag: [1e2, 1e2, 1e2, 1e3, 1e3, 1e3],
            candidates: 8,
            elites: 2,
            mutation: 0.3,
            improve: true,
            improve_order: ImproveOrder::Sequential,
            improve_mode: ImproveMode::FixedPoint,
            starts: DEFAULT_STARTS,
            margin: DEFAULT_MARGIN,
        }
    }
}
