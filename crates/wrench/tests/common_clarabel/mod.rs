//! Fixtures shared by the `clarabel_*` tests: TORO's mass, limits and weights (Table I of
//! Mesesan et al. 2019), scene builders, and checks written out independently of the crate
//! (the constraints in their physical form, G_k from the paper's formula).

// Each test file uses a different subset of these helpers.
#![allow(dead_code)]

use mcdcm_wrench::{
    ClarabelSolver, ContactLimits, WrenchContact, WrenchProblem, WrenchSolution, WrenchSolver,
};
use nalgebra::{Matrix3, Matrix6, Quaternion, UnitQuaternion, Vector3, Vector6};

/// TORO's mass m (kg).
pub const MASS: f64 = 76.4;
/// Gravitational acceleration g (m/s²).
pub const GRAVITY: f64 = 9.81;
/// Diagonal of Q (Table I).
pub const Q_DIAG: [f64; 6] = [1e2, 1e2, 1e2, 1e3, 1e3, 1e3];
/// w_div,max (Table I).
pub const W_DIV_MAX: f64 = 1.0;
/// Relative tolerance of comparisons with hand-derived optima. Measured errors are ≤ 1e-11
/// relative (clarabel at tolerance 1e-10); 1e-8 leaves margin while still catching a solver
/// that stops early or a wrong constraint row.
pub const REL_TOL: f64 = 1e-8;
/// Height of the reference CoM above the soles used by most scenes (m).
pub const COM_HEIGHT: f64 = 0.9;
/// Lateral offset of each ankle from the body's sagittal plane (m), Table I Δp_hip.
pub const FOOT_Y: f64 = 0.113;

/// A scene: the stance's contacts, the reference CoM x_d (m) and the reference wrench w_d.
pub type Scene = (Vec<WrenchContact>, Vector3<f64>, Vector6<f64>);

/// TORO's weight m g (N).
pub fn weight() -> f64 {
    MASS * GRAVITY
}

/// Foot limits (Table I).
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

/// Hand limits (Table I).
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

/// A flat foot (identity rotation) with its ankle point at `position`.
pub fn foot_at(position: Vector3<f64>) -> WrenchContact {
    WrenchContact {
        position,
        rotation: Matrix3::identity(),
        limits: foot_limits(),
    }
}

/// Both feet at (0, ±0.113, 0), flat.
pub fn two_feet() -> [WrenchContact; 2] {
    [
        foot_at(Vector3::new(0.0, FOOT_Y, 0.0)),
        foot_at(Vector3::new(0.0, -FOOT_Y, 0.0)),
    ]
}

/// Orientation of a wall contact whose normal (contact z) points along −x (a wall in front of
/// the robot): contact x = world z, contact y = world y, contact z = −world x, i.e. a rotation
/// of −90° about the world y axis.
pub fn wall_rotation() -> Matrix3<f64> {
    Matrix3::new(
        0.0, 0.0, -1.0, //
        0.0, 1.0, 0.0, //
        1.0, 0.0, 0.0,
    )
}

/// A hand pressing on a wall (normal along −x) at `position`.
pub fn hand_on_wall(position: Vector3<f64>) -> WrenchContact {
    WrenchContact {
        position,
        rotation: wall_rotation(),
        limits: hand_limits(),
    }
}

/// Both hands on a wall at x = 0.62, at shoulder height (CoM + 0.45 m) and y = ±0.25 m.
pub fn two_hands_on_wall() -> [WrenchContact; 2] {
    [
        hand_on_wall(Vector3::new(0.62, 0.25, COM_HEIGHT + 0.45)),
        hand_on_wall(Vector3::new(0.62, -0.25, COM_HEIGHT + 0.45)),
    ]
}

/// w_d = (m ẍ_d − m g, 0) for a CoM acceleration `acc` (m/s²), g = (0 0 −g).
pub fn w_d_for_acceleration(acc: Vector3<f64>) -> Vector6<f64> {
    let f = MASS * (acc + Vector3::new(0.0, 0.0, GRAVITY));
    Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
}

/// Gravity compensation w_d = (0 0 m g 0 0 0).
pub fn static_w_d() -> Vector6<f64> {
    w_d_for_acceleration(Vector3::zeros())
}

/// One solve with a fresh default [`ClarabelSolver`].
pub fn solve(contacts: &[WrenchContact], com: Vector3<f64>, w_d: Vector6<f64>) -> WrenchSolution {
    solve_with(&mut ClarabelSolver::new(), contacts, com, w_d)
}

/// One solve with `solver`.
pub fn solve_with(
    solver: &mut ClarabelSolver,
    contacts: &[WrenchContact],
    com: Vector3<f64>,
    w_d: Vector6<f64>,
) -> WrenchSolution {
    solver.solve(&WrenchProblem {
        contacts,
        com,
        w_d,
        q_diag: Q_DIAG,
    })
}

/// The largest violation (N or N·m, ≤ 0 when strictly inside) of the paper's contact-wrench
/// constraints (Sec. V-C list), evaluated in their physical form on each returned wrench.
pub fn max_violation(contacts: &[WrenchContact], solution: &WrenchSolution) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for (contact, w) in contacts.iter().zip(&solution.wrenches) {
        let l = &contact.limits;
        let (fx, fy, fz, tx, ty, tz) = (w[0], w[1], w[2], w[3], w[4], w[5]);
        // CoP (−τ_y/f_z, τ_x/f_z) inside the box, scaled by f_z so the violation is in N·m.
        let violations = [
            l.fz_min - fz,
            fz - l.fz_max,
            fx.abs() - l.mu * fz,
            fy.abs() - l.mu * fz,
            tz.abs() - l.tau_z_max,
            -ty - l.cop_max[0] * fz,
            l.cop_min[0] * fz + ty,
            tx - l.cop_max[1] * fz,
            l.cop_min[1] * fz - tx,
        ];
        for v in violations {
            worst = worst.max(v);
        }
    }
    worst
}

/// The skew matrix [v×] with [v×] u = v × u.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(
        0.0, -v.z, v.y, //
        v.z, 0.0, -v.x, //
        -v.y, v.x, 0.0,
    )
}

/// G_k written out from the paper: [[R, 0], [[(p − x_d)×] R, R]].
pub fn grasp_by_hand(contact: &WrenchContact, com: &Vector3<f64>) -> Matrix6<f64> {
    let r = contact.rotation;
    let lever = skew(&(contact.position - com)) * r;
    let mut g = Matrix6::zeros();
    for i in 0..3 {
        for j in 0..3 {
            g[(i, j)] = r[(i, j)];
            g[(i + 3, j)] = lever[(i, j)];
            g[(i + 3, j + 3)] = r[(i, j)];
        }
    }
    g
}

/// Σ_k G_k w_k, the total contact wrench at the CoM, from [`grasp_by_hand`].
pub fn wrench_at_com(
    contacts: &[WrenchContact],
    com: &Vector3<f64>,
    solution: &WrenchSolution,
) -> Vector6<f64> {
    contacts
        .iter()
        .zip(&solution.wrenches)
        .map(|(c, w)| grasp_by_hand(c, com) * w)
        .sum()
}

/// ½ vᵀ Q v.
pub fn weighted_half_square(v: &Vector6<f64>) -> f64 {
    0.5 * (0..6).map(|i| Q_DIAG[i] * v[i] * v[i]).sum::<f64>()
}

/// Largest absolute entry of a − b.
pub fn max_abs_diff(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a - b).amax()
}

/// blockdiag(R, R) v: a wrench expressed in rotated world axes.
pub fn rotate_wrench(r: &Matrix3<f64>, v: &Vector6<f64>) -> Vector6<f64> {
    let f = r * v.fixed_rows::<3>(0);
    let t = r * v.fixed_rows::<3>(3);
    Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
}

/// The scene rotated rigidly by `r` about the world origin: contact positions and frames, the
/// CoM and w_d.
pub fn rotate_scene(
    r: &Matrix3<f64>,
    contacts: &[WrenchContact],
    com: &Vector3<f64>,
    w_d: &Vector6<f64>,
) -> Scene {
    let rotated = contacts
        .iter()
        .map(|c| WrenchContact {
            position: r * c.position,
            rotation: r * c.rotation,
            limits: c.limits,
        })
        .collect();
    (rotated, r * com, rotate_wrench(r, w_d))
}

/// A small deterministic generator (64-bit LCG, Knuth's constants) of uniform samples in [0, 1).
pub struct Lcg(pub u64);

impl Lcg {
    /// Next sample in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A rotation uniformly distributed on SO(3) (Shoemake's unit-quaternion construction).
    pub fn rotation(&mut self) -> Matrix3<f64> {
        let (u1, u2, u3) = (self.uniform(), self.uniform(), self.uniform());
        let tau = std::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let quaternion = Quaternion::new(
            a * (tau * u2).sin(),
            a * (tau * u2).cos(),
            b * (tau * u3).sin(),
            b * (tau * u3).cos(),
        );
        UnitQuaternion::from_quaternion(quaternion)
            .to_rotation_matrix()
            .into_inner()
    }
}

/// The exact optimal divergent wrench when flat feet at sole height 0 must hold the static
/// w_d = (0 0 m g 0 0 0) with the CoM `overhang` metres ahead of the toes (x_CoM − 0.11 > 0) and
/// `height` metres above the soles, the feet placed symmetrically about the CoM's sagittal plane.
///
/// Derivation. Sum the feet: F = Σ f_k, τ_y,k ≥ −0.11 f_z,k (CoP x ≤ 0.11). The y moment about
/// the CoM is T_y = Σ [(p_k − x_d) × f_k]_y + τ_y,k = Σ (−h f_x,k + (x_CoM) f_z,k) + τ_y,k
/// ≥ c F_z − h F_x with c = overhang, h = height. Hence, for every feasible w,
/// `2 J ≥ 100 F_x² + 100 (F_z − m g)² + 1000 max(0, c F_z − h F_x)²`. Minimising the smooth
/// branch (normal equations of a 3-row least-squares problem in (F_x, F_z)) gives
/// det = 10⁴ + 10⁵ (c² + h²), F_x = 10⁵ c h m g / det, F_z = 100 (100 + 1000 h²) m g / det,
/// T_y = c F_z − h F_x = 10⁴ c m g / det > 0, so the max(0, ·) branch is active there and this is
/// the global minimum of the bound. It is attained (split F equally between the feet, CoP at the
/// toes, F_y = T_x = T_z = 0 by symmetry) provided F_x ≤ μ F_z and f_z,min ≤ F_z/2 ≤ f_z,max,
/// which the function asserts. Q is positive definite, so the optimal w_div is unique:
/// w_div = (F_x, 0, F_z − m g, 0, T_y, 0).
pub fn toe_overhang_optimum(overhang: f64, height: f64) -> Vector6<f64> {
    let (c, h, mg) = (overhang, height, weight());
    assert!(c > 0.0, "the derivation needs the CoM ahead of the toes");
    let det = 1e4 + 1e5 * (c * c + h * h);
    let fx = 1e5 * c * h * mg / det;
    let fz = 100.0 * (100.0 + 1000.0 * h * h) * mg / det;
    let ty = c * fz - h * fx;
    let limits = foot_limits();
    assert!(
        fx <= limits.mu * fz,
        "friction would bind: derivation invalid"
    );
    assert!((limits.fz_min..=limits.fz_max).contains(&(fz / 2.0)));
    Vector6::new(fx, 0.0, fz - mg, 0.0, ty, 0.0)
}
