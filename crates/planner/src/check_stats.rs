//! Counters of the wrench checks of one planning run, per stance: how many verdicts were asked
//! for, how each was reached (which certificate, or a QP, and whether the QP's warm start
//! confirmed its remembered active set directly). They change no decision; they are the profile
//! behind `mcdcm bench`.

/// How the wrench checks of one stance were decided.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StanceCheckStats {
    /// Wrench checks (a sample or a trial of Algorithm 1): one verdict each.
    pub checks: u64,
    /// Checks that failed.
    pub rejected: u64,
    /// Corner verdicts (the four corners of the margin's square, or δ = 0 without a margin).
    pub corners: u64,
    /// Corners certified by a known optimum as it is: the same sample's of the previous
    /// candidate, the stance's last one at this corner, another corner's of this sample.
    pub plain: [u64; 3],
    /// Corners certified by the same optima with their divergence shared among the contacts.
    pub corrected: [u64; 3],
    /// Corners certified by a Newton step of the corner's solver from its last optimum on its
    /// active set ([`mcdcm_wrench::WrenchSolver::certify`]).
    pub newton: u64,
    /// Corners certified inside an interpolated block, between two certified samples
    /// ([`crate::checker`]).
    pub interpolated: u64,
    /// Corners of Algorithm 1's trials found infeasible by a dual lower bound, without a QP.
    pub refuted: u64,
    /// Corners decided by a QP.
    pub qps: u64,
    /// QPs whose warm start confirmed the remembered active set directly (the cheap path).
    pub qps_reused: u64,
    /// QPs whose corner failed.
    pub qps_failed: u64,
}

impl StanceCheckStats {
    /// Corners certified without a QP.
    pub fn certified(&self) -> u64 {
        self.plain.iter().sum::<u64>()
            + self.corrected.iter().sum::<u64>()
            + self.newton
            + self.interpolated
    }

    /// Adds `other` to these counts.
    pub fn add(&mut self, other: &StanceCheckStats) {
        self.checks += other.checks;
        self.rejected += other.rejected;
        self.corners += other.corners;
        for i in 0..3 {
            self.plain[i] += other.plain[i];
            self.corrected[i] += other.corrected[i];
        }
        self.newton += other.newton;
        self.interpolated += other.interpolated;
        self.refuted += other.refuted;
        self.qps += other.qps;
        self.qps_reused += other.qps_reused;
        self.qps_failed += other.qps_failed;
    }
}

/// The counters of every stance of a scenario.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CheckStats {
    /// One entry per stance σ1 … σN.
    pub stances: Vec<StanceCheckStats>,
}

impl CheckStats {
    /// Zero counts for `n` stances.
    pub fn new(n: usize) -> Self {
        CheckStats {
            stances: vec![StanceCheckStats::default(); n],
        }
    }

    /// The sum over the stances.
    pub fn total(&self) -> StanceCheckStats {
        let mut t = StanceCheckStats::default();
        for s in &self.stances {
            t.add(s);
        }
        t
    }
}
