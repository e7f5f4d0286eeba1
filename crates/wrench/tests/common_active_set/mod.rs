//! Shared helpers of the `active_set_*` tests: TORO's parameters (Table I), a seeded random
//! instance generator (SplitMix64, no dependencies) and a constraint check.
#![allow(dead_code)]

use mcdcm_wrench::{
    ContactLimits, WrenchContact, WrenchProblem, WrenchSolution, contact_constraints,
};
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3, Vector6};

/// TORO's mass (kg).
pub const MASS: f64 = 76.4;
/// Gravitational acceleration g (m/s²).
pub const GRAVITY: f64 = 9.81;
/// Q of Table I.
pub const Q_TORO: [f64; 6] = [1e2, 1e2, 1e2, 1e3, 1e3, 1e3];
/// w_div,max of Table I.
pub const W_DIV_MAX: f64 = 1.0;

/// Foot limits of Table I.
pub fn foot_limits() -> ContactLimits {
    ContactLimits {
        mu: 0.4,
        fz_min: 50.0,
        fz_max: 900.0,
        tau_z_max: 9.0,
        cop_min: [-0.05, -0.035],
        cop_max: [0.11, 0.035],
    }
}

/// Hand limits of Table I.
pub fn hand_limits() -> ContactLimits {
    ContactLimits {
        mu: 0.4,
        fz_min: 20.0,
        fz_max: 50.0,
        tau_z_max: 5.0,
        cop_min: [-0.025, -0.025],
        cop_max: [0.025, 0.025],
    }
}

/// A contact with an identity frame.
pub fn flat(position: [f64; 3], limits: ContactLimits) -> WrenchContact {
    WrenchContact {
        position: Vector3::from(position),
        rotation: Matrix3::identity(),
        limits,
    }
}

/// The gravity-compensation reference wrench w_d = (m ẍ − m g, 0) for an acceleration ẍ (m/s²).
pub fn reference_wrench(acc: Vector3<f64>) -> Vector6<f64> {
    let f = MASS * (acc + Vector3::new(0.0, 0.0, GRAVITY));
    Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
}

/// Largest violation `max(A_k w_k − b_k)` over all contacts of a solution (N or N·m), checked
/// with the dense rows of [`contact_constraints`].
pub fn max_violation(contacts: &[WrenchContact], sol: &WrenchSolution) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for (c, w) in contacts.iter().zip(&sol.wrenches) {
        let (a, b) = contact_constraints(&c.limits);
        for (row, b_i) in a.iter().zip(b) {
            let lhs: f64 = row.iter().zip(w.iter()).map(|(a, w)| a * w).sum();
            worst = worst.max(lhs - b_i);
        }
    }
    worst
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, fixed, seedable generator.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform integer in lo..=hi.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }

    /// A uniformly distributed unit vector.
    pub fn direction(&mut self) -> Unit<Vector3<f64>> {
        loop {
            let v = Vector3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 1e-3 && n <= 1.0 {
                return Unit::new_normalize(v);
            }
        }
    }

    /// A rotation from an axis and angle (rad).
    pub fn rotation(&mut self, max_angle: f64) -> Matrix3<f64> {
        let axis = self.direction();
        let angle = self.range(-max_angle, max_angle);
        *UnitQuaternion::from_axis_angle(&axis, angle)
            .to_rotation_matrix()
            .matrix()
    }
}

/// Limits around `base`: every positive quantity scaled by a factor in [1 − s, 1 + s], with
/// f_z,max kept at least 20 % above f_z,min so the limits stay consistent.
fn perturbed(rng: &mut SplitMix64, base: ContactLimits, s: f64) -> ContactLimits {
    let mut f = || rng.range(1.0 - s, 1.0 + s);
    let fz_min = base.fz_min * f();
    ContactLimits {
        mu: base.mu * f(),
        fz_min,
        fz_max: (base.fz_max * f()).max(1.2 * fz_min),
        tau_z_max: base.tau_z_max * f(),
        cop_min: [base.cop_min[0] * f(), base.cop_min[1] * f()],
        cop_max: [base.cop_max[0] * f(), base.cop_max[1] * f()],
    }
}

/// One stance of the random set with a CoM trajectory sampled at `samples` instants.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub contacts: Vec<WrenchContact>,
    /// CoM positions x_d (m), one per sample.
    pub com: Vec<Vector3<f64>>,
    /// Reference wrenches w_d, one per sample.
    pub w_d: Vec<Vector6<f64>>,
}

impl Scenario {
    pub fn problem(&self, i: usize) -> WrenchProblem<'_> {
        WrenchProblem {
            contacts: &self.contacts,
            com: self.com[i],
            w_d: self.w_d[i],
            q_diag: Q_TORO,
        }
    }

    pub fn len(&self) -> usize {
        self.com.len()
    }
}

/// The contact frame of a random surface: near-flat, tilted, a wall (normal horizontal) or any.
fn surface_frame(rng: &mut SplitMix64) -> Matrix3<f64> {
    let yaw = *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rng.range(-3.2, 3.2))
        .to_rotation_matrix()
        .matrix();
    let u = rng.unit();
    if u < 0.3 {
        yaw * rng.rotation(10f64.to_radians())
    } else if u < 0.6 {
        yaw * rng.rotation(45f64.to_radians())
    } else if u < 0.85 {
        // A wall: normal turned 90° about a horizontal axis (then yawed).
        let sign = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
        let wall =
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), sign * std::f64::consts::FRAC_PI_2);
        yaw * wall.to_rotation_matrix().matrix() * rng.rotation(5f64.to_radians())
    } else {
        rng.rotation(std::f64::consts::PI)
    }
}

/// A random stance of 1..=4 contacts (feet low, hands high; random frames and limits around
/// TORO's) with a smooth CoM trajectory of `samples` points `dt` apart, so consecutive instances
/// vary slowly like time samples of a plan. Six stances in ten are "balanced" (CoM above the
/// feet's CoP boxes, gentle sway), the rest "wild" (CoM anywhere near the contacts, larger
/// accelerations), which gives both feasible and infeasible instances for every K.
pub fn random_scenario(rng: &mut SplitMix64, samples: usize, dt: f64) -> Scenario {
    let k_count = rng.int(1, 4);
    let mut contacts = Vec::with_capacity(k_count);
    let mut feet = 0;
    for k in 0..k_count {
        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
        let foot = k < 2 && rng.unit() < 0.8;
        let (position, limits) = if foot {
            feet += 1;
            (
                Vector3::new(
                    rng.range(-0.3, 0.3),
                    side * 0.113 + rng.range(-0.1, 0.1),
                    rng.range(-0.05, 0.3),
                ),
                perturbed(rng, foot_limits(), 0.5),
            )
        } else {
            (
                Vector3::new(
                    rng.range(-0.2, 0.6),
                    side * rng.range(0.2, 0.6),
                    rng.range(0.5, 1.5),
                ),
                perturbed(rng, hand_limits(), 0.5),
            )
        };
        let rotation = if foot {
            let u = rng.unit();
            if u < 0.4 {
                Matrix3::identity()
            } else if u < 0.9 {
                rng.rotation(25f64.to_radians())
            } else {
                surface_frame(rng)
            }
        } else {
            surface_frame(rng)
        };
        contacts.push(WrenchContact {
            position,
            rotation,
            limits,
        });
    }
    // The centre of the CoP boxes of the feet (of all contacts if there is no foot), in world.
    let supporting: Vec<_> = contacts
        .iter()
        .take(if feet > 0 { feet } else { k_count })
        .collect();
    let support = supporting
        .iter()
        .map(|c| {
            let l = &c.limits;
            let centre = Vector3::new(
                0.5 * (l.cop_min[0] + l.cop_max[0]),
                0.5 * (l.cop_min[1] + l.cop_max[1]),
                0.0,
            );
            c.position + c.rotation * centre
        })
        .sum::<Vector3<f64>>()
        / supporting.len() as f64;
    let balanced = rng.unit() < 0.6;
    let (base, amp, acc_bias) = if balanced {
        (
            support
                + Vector3::new(
                    rng.range(-0.03, 0.03),
                    rng.range(-0.03, 0.03),
                    rng.range(0.7, 1.0),
                ),
            Vector3::new(
                rng.range(0.0, 0.08),
                rng.range(0.0, 0.05),
                rng.range(0.0, 0.03),
            ),
            Vector3::new(
                rng.range(-0.5, 0.5),
                rng.range(-0.5, 0.5),
                rng.range(-1.0, 1.0),
            ),
        )
    } else {
        (
            Vector3::new(
                support.x + rng.range(-0.15, 0.15),
                support.y + rng.range(-0.1, 0.1),
                rng.range(0.7, 1.0),
            ),
            Vector3::new(
                rng.range(0.0, 0.2),
                rng.range(0.0, 0.15),
                rng.range(0.0, 0.05),
            ),
            Vector3::new(
                rng.range(-1.5, 1.5),
                rng.range(-1.5, 1.5),
                rng.range(-2.0, 2.0),
            ),
        )
    };
    let omega = rng.range(0.5, 6.0);
    let phase = Vector3::new(
        rng.range(0.0, 6.3),
        rng.range(0.0, 6.3),
        rng.range(0.0, 6.3),
    );
    let mut com = Vec::with_capacity(samples);
    let mut w_d = Vec::with_capacity(samples);
    for i in 0..samples {
        let t = i as f64 * dt;
        let s = Vector3::new(
            (omega * t + phase.x).sin(),
            (omega * t + phase.y).sin(),
            (omega * t + phase.z).sin(),
        );
        com.push(base + amp.component_mul(&s));
        let acc = -omega * omega * amp.component_mul(&s) + acc_bias;
        w_d.push(reference_wrench(acc));
    }
    Scenario { contacts, com, w_d }
}

/// The deterministic random set: `scenarios` stances × `samples` instants.
pub fn random_set(seed: u64, scenarios: usize, samples: usize) -> Vec<Scenario> {
    let mut rng = SplitMix64::new(seed);
    (0..scenarios)
        .map(|_| random_scenario(&mut rng, samples, 0.02))
        .collect()
}

/// Limits with each field degenerate with probability 1/8.
pub fn degenerate_limits(rng: &mut SplitMix64) -> ContactLimits {
    let mut l = if rng.unit() < 0.5 {
        foot_limits()
    } else {
        hand_limits()
    };
    let mut odd = || rng.unit() < 0.125;
    if odd() {
        l.mu = 0.0;
    }
    if odd() {
        l.fz_max = l.fz_min;
    }
    if odd() {
        l.tau_z_max = 0.0;
    }
    if odd() {
        l.cop_max[0] = l.cop_min[0];
    }
    if odd() {
        l.cop_min[1] = 0.0;
        l.cop_max[1] = 0.0;
    }
    // Inconsistent limits, rarer.
    if rng.unit() < 1.0 / 32.0 {
        l.fz_min = 1.5 * l.fz_max;
    }
    if rng.unit() < 1.0 / 32.0 {
        l.cop_min[0] = l.cop_max[0] + 0.01;
    }
    l
}

/// Whether the limits admit any wrench: f_z range, CoP box and τ_z range non-empty.
pub fn consistent(l: &ContactLimits) -> bool {
    l.fz_min <= l.fz_max
        && l.cop_min[0] <= l.cop_max[0]
        && l.cop_min[1] <= l.cop_max[1]
        && l.tau_z_max >= 0.0
}
