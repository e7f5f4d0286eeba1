//! Shared fixtures for the integration tests: long multi-contact VRP plans and an independent
//! transcription of the VRP quintic (15). Nothing here calls the code under test except to build
//! `SegmentSpec` values.

// Each test binary uses a different subset of these helpers.
#![allow(dead_code)]

use mcdcm_dcm::{GRAVITY, SegmentSpec, Vector3, time_constant};

/// DCM time constant of the paper's Table I: Δz_vrp = 0.9 m, b ≈ 0.3029 s.
pub fn b_paper() -> f64 {
    time_constant(0.9, GRAVITY)
}

/// A plan of alternating fixed- and transition-VRP segments (Sec. V-D).
#[derive(Debug, Clone)]
pub struct Plan {
    /// Initial CoM x_0 (m), deliberately not on the first VRP.
    pub x0: Vector3<f64>,
    /// Final DCM ξ_d,T,N (m).
    pub xi_end: Vector3<f64>,
    /// The segments.
    pub specs: Vec<SegmentSpec>,
}

impl Plan {
    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.specs.iter().map(|s| s.duration).sum()
    }
}

/// VRP moves of 0.1–0.6 m in 3-D, one per transition.
const MOVES: [[f64; 3]; 7] = [
    [0.30, 0.10, 0.05],
    [0.10, -0.50, 0.30],
    [0.05, 0.08, -0.06],
    [0.40, 0.20, 0.10],
    [-0.20, 0.30, -0.25],
    [0.25, -0.15, 0.00],
    [0.10, 0.05, 0.08],
];
/// Durations of the fixed-VRP segments (s); 8 of them.
const FIXED: [f64; 8] = [10.0, 0.2, 9.0, 0.3, 10.0, 2.5, 7.0, 10.0];
/// Durations of the transition-VRP segments (s); 7 of them.
const TRANSITION: [f64; 7] = [0.2, 1.2, 0.25, 4.0, 0.2, 10.0, 0.5];

/// `cycles` repetitions of a 65.35 s, 15-segment pattern (fixed, transition, fixed, ..., fixed),
/// with durations 0.2–10 s; the VRP keeps moving on from cycle to cycle. `xi_offset` is added
/// to the last VRP to form ξ_d,T,N.
pub fn plan(cycles: usize, xi_offset: Vector3<f64>) -> Plan {
    let mut nu = Vector3::new(0.0, 0.0, 0.9);
    let x0 = nu + Vector3::new(0.05, -0.03, 0.02);
    let mut specs = Vec::new();
    for c in 0..cycles {
        for j in 0..MOVES.len() {
            // Between cycles the first fixed segment of the next cycle follows the last one.
            if !(c > 0 && j == 0) {
                specs.push(SegmentSpec::fixed(FIXED[j], nu));
            }
            let m = MOVES[j];
            let sign = if c % 2 == 0 { 1.0 } else { -1.0 };
            let next = nu + Vector3::new(sign * m[0], sign * m[1], m[2] * sign);
            specs.push(SegmentSpec::transition(TRANSITION[j], nu, next));
            nu = next;
        }
        specs.push(SegmentSpec::fixed(FIXED[MOVES.len()], nu));
    }
    Plan {
        x0,
        xi_end: nu + xi_offset,
        specs,
    }
}

/// The ≥ 60 s plan: 15 segments, 65.35 s, coming to rest on the last VRP.
pub fn plan_60s() -> Plan {
    plan(1, Vector3::zeros())
}

/// A ≥ 120 s plan: 29 segments, 120.7 s, ending about 2.7 cm off the last VRP.
pub fn plan_120s() -> Plan {
    plan(2, Vector3::new(0.02, -0.01, 0.015))
}

/// Eq. (15) and its first two time derivatives written out literally:
/// (ν, ν̇, ν̈) at local time `t` of `spec`.
pub fn vrp_literal(spec: &SegmentSpec, t: f64) -> [Vector3<f64>; 3] {
    let big_t = spec.duration;
    let s = t / big_t;
    let d = spec.vrp_end - spec.vrp_start;
    let p = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
    let dp = 30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4);
    let ddp = 60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3);
    [
        spec.vrp_start + d * p,
        d * (dp / big_t),
        d * (ddp / (big_t * big_t)),
    ]
}

/// Largest absolute component of `v`.
pub fn amax(v: &Vector3<f64>) -> f64 {
    v.amax()
}
