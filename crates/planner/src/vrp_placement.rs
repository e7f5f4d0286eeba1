//! # Automatic VRP placement: the point of largest static margin of a stance
//!
//! A stance may leave its reference VRP ν_{d,i} out; the planner then places it where the
//! stance tolerates the largest error of the VRP at rest.
//!
//! ## Static margin
//! At rest in stance σ with the CoM at p (m) the VRP equals p and ẍ = 0. If the VRP is off by
//! δ = (δ_x, δ_y, 0), eq. (12) gives ẍ = (x − ν)/b² = −δ/b², so the desired wrench at the CoM
//! (the planner's w_d = (m ẍ_d − m g, 0), torques about p) is
//!
//! ```text
//! w_d(δ) = (−m δ_x/b², −m δ_y/b², m g, 0, 0, 0)        (N, N·m).
//! ```
//!
//! w_d(δ) is *realisable* at p when there are contact wrenches w_k = (f_k, τ_k) (contact
//! frames) satisfying every contact's 12 rows A_k w_k ≤ b_k
//! ([`mcdcm_wrench::contact_constraints`], the rows of the planner's QP) with
//!
//! ```text
//! Σ_k R_k f_k = F(δ) = (−m δ_x/b², −m δ_y/b², m g),
//! Σ_k (p_k − p) × R_k f_k + R_k τ_k = 0,
//! ```
//!
//! i.e. with zero divergent wrench. The **static margin** h(p) is the largest half-width h
//! such that w_d(δ) is realisable at p for every δ in the square |δ_x|, |δ_y| ≤ h.
//!
//! **Four corners suffice.** At fixed p the realisable wrenches form a convex polytope W_p (the
//! image of the product of the contacts' polytopes under the linear map G), and w_d(δ) is
//! affine in δ. Every δ of the square is a convex combination Σ λ_c δ_c of its corners, so
//! w_d(δ) = Σ λ_c w_d(δ_c); if every w_d(δ_c) ∈ W_p, then w_d(δ) ∈ W_p by convexity (the
//! wrenches Σ λ_c w_c realise it). Conversely the corners belong to the square. Hence h(p) ≥ h
//! iff the four corner wrenches δ_c = (±h, ±h) are realisable at p.
//!
//! ## The placement problem
//! The CoM height z is fixed per stance ([`placement_height`]); the unknowns are p_x, p_y.
//! Write p = o + u with o the mean of the contacts' CoP-box centres (the middle of each sole or
//! palm, [`support_centre`]) at height z and
//! u = (u_x, u_y, 0). For a *fixed* h each corner c has a fixed force F_c, and with
//! Σ_k f_k = F_c the torque balance reads Σ_k (p_k − o) × R_k f_k + R_k τ_k − u × F_c = 0,
//! which is **linear in (u, w)** because F_c is a constant. So "some p has h(p) ≥ h" is one
//! linear feasibility problem over (u_x, u_y) and the 4 K wrenches (four copies of the stance's
//! rows, 6 equalities per corner). Its feasible set P(h) = {p : h(p) ≥ h} is convex and shrinks
//! as h grows (a smaller square lies inside a larger one), so h* = max_p h(p) is found by
//! **bisection on h** ([`MARGIN_TOLERANCE`] = 1 µm), each step solved by clarabel.
//!
//! **Tie-break.** P(h) may be a segment even at h* (e.g. two feet side by side are limited by
//! the soles' length, not by their spread). To make p* well defined the problem of each step is
//! the strictly convex QP min ½|u|² over P(h): p* is the point of P(h_lo) **nearest the
//! centre o**, where h_lo is the largest h the bisection proved feasible (h* − h_lo ≤
//! [`MARGIN_TOLERANCE`]). Same contacts, same robot, same p*, bit for bit (clarabel is
//! deterministic; the contacts enter in name order, so their order in the stance does not
//! matter either).
//!
//! **Margin of a given p.** With p fixed the corner forces are affine in h and the torque
//! balance about p has no u term, so h(p) is one linear programme: max h over (h, w) subject
//! to the same rows, 0 ≤ h ≤ [`MAX_STATIC_MARGIN`] ([`static_margin_at`]). It is what the
//! bisection with p fixed would converge to, exactly. It is also reported for hand-placed VRPs
//! (`None` when w_d(0) is not realisable there: the stance cannot hold the robot at rest with
//! the CoM at that VRP).
//!
//! ## Reachability
//! The CoM at p* must reach every contact of the stance within the joint limits (the RRP
//! inverse kinematics (23), [`LimitCheck`], as the checker tests). When it does not, the
//! placement walks back along the path of tie-break points q(h) = argmin_{p ∈ P(h)} |p − o|
//! (which moves towards the centre o as h decreases and P(h) grows) and keeps the largest h,
//! found by bisection to [`MARGIN_TOLERANCE`], whose point q(h) is reachable; the reported
//! margin is that point's h(q). If not even q(0) is reachable the stance is an error
//! ([`PlacementError::Unreachable`], naming the limb and joint): give that stance a `vrp`.
//!
//! ## Cost
//! One LP has 2 + 24 K unknowns and 4 (6 + 12 K) rows (K ≤ 4: 98 unknowns, 216 rows);
//! a placement takes about 20 of them. Identical stances (same contacts, same height) are
//! placed once per scenario ([`place_vrps`]).

use std::collections::BTreeMap;
use std::panic::{self, AssertUnwindSafe};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use mcdcm_robot::{Joint, Limb, LimitCheck, RobotModel, Stance, inverse_kinematics};
use mcdcm_wrench::{
    CONSTRAINTS_PER_CONTACT, MAX_CONTACTS, WrenchContact, contact_constraints, grasp_block,
};
use nalgebra::{Vector2, Vector3};

/// Width of the bisection's final bracket on h (m): h* − h_lo ≤ this.
pub const MARGIN_TOLERANCE: f64 = 1e-6;

/// Largest static margin considered (m); a stance that tolerates more is reported with this.
pub const MAX_STATIC_MARGIN: f64 = 10.0;

/// The corners (s_x, s_y) of the square of VRP offsets, δ_c = h (s_x, s_y).
const CORNERS: [(f64, f64); 4] = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];

/// Entries of a contact wrench.
const WRENCH_DIM: usize = 6;

/// Why a stance's VRP could not be placed.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    /// No CoM position at the height lets the contacts carry the robot at rest.
    #[error(
        "no CoM position at height z = {z:.3} m lets its contacts hold the robot at rest (weight \
         m g = {weight:.1} N, contact rows of Table I): it cannot stand still in this stance"
    )]
    NotStatic {
        /// CoM height used (m).
        z: f64,
        /// m g (N).
        weight: f64,
    },
    /// Even the statically feasible point nearest the contacts' centre is out of reach.
    #[error(
        "the CoM at the statically feasible point nearest the contacts' centre ({:.3}, {:.3}, \
         {:.3}) m does not reach the contact of {limb}: joint {} = {value:.4} {} is beyond its \
         limit {limit:.4}",
        .vrp[0], .vrp[1], .vrp[2], .joint.name(), joint_unit(*.joint)
    )]
    Unreachable {
        /// The point tried (m).
        vrp: [f64; 3],
        /// The limb that does not reach its contact.
        limb: Limb,
        /// The joint beyond its limit.
        joint: Joint,
        /// Its value (rad or m).
        value: f64,
        /// The limit (rad or m).
        limit: f64,
    },
    /// The stance has more contacts than the model's limbs, or none.
    #[error("a stance has 1 ..= {MAX_CONTACTS} contacts, this one has {count}")]
    Contacts {
        /// Its contact count.
        count: usize,
    },
}

/// The unit of a joint's value: rad for α and β, m for d.
fn joint_unit(j: Joint) -> &'static str {
    if j == Joint::D { "m" } else { "rad" }
}

/// A placed VRP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The VRP p* (m), at the stance's height.
    pub vrp: Vector3<f64>,
    /// Its static margin h(p*) (m).
    pub static_margin: f64,
    /// The largest static margin at that height ignoring reachability, h* (to
    /// [`MARGIN_TOLERANCE`]) (m); larger than `static_margin` only when the reach restricted p.
    pub best_margin: f64,
    /// LPs/QPs solved.
    pub solves: usize,
}

/// Every stance's VRP with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct StanceVrps {
    /// ν_{d,i} of every stance (m).
    pub vrps: Vec<Vector3<f64>>,
    /// Whether each was placed here (the stance gave none).
    pub auto: Vec<bool>,
    /// The static margin of each (m); `None` where the stance cannot hold the robot at rest
    /// with the CoM at its (given) VRP.
    pub static_margins: Vec<Option<f64>>,
    /// Placements actually computed (identical stances share one).
    pub placements_computed: usize,
}

/// The wrench-QP contacts of a stance with their limits (Table I), in contact-name order.
pub fn stance_contacts(robot: &RobotModel, stance: &Stance) -> Vec<WrenchContact> {
    let mut list: Vec<_> = stance.contacts.iter().collect();
    list.sort_by(|a, b| a.name.cmp(&b.name));
    list.into_iter()
        .map(|c| crate::checker::wrench_contact(robot, c))
        .collect()
}

/// The mean height of a stance's foot contacts, or of all its contacts when it has no foot (m).
pub fn support_height(stance: &Stance) -> f64 {
    let feet: Vec<f64> = stance
        .contacts
        .iter()
        .filter(|c| c.limb.is_foot())
        .map(|c| c.position.z)
        .collect();
    let zs: Vec<f64> = if feet.is_empty() {
        stance.contacts.iter().map(|c| c.position.z).collect()
    } else {
        feet
    };
    zs.iter().sum::<f64>() / zs.len().max(1) as f64
}

/// The CoM height at which a stance's VRP is placed: its [`support_height`] plus `com_height`,
/// the CoM's height above the support (m). The scenario uses x_0's height above the first
/// stance's support when it gives `x0`, else Δz_vrp (`docs/scenario-format.md`).
pub fn placement_height(stance: &Stance, com_height: f64) -> f64 {
    support_height(stance) + com_height
}

/// The forces of the four corner offsets of half-width `h`: F_c = (−m s_x h/b², −m s_y h/b², m g).
fn corner_force(robot: &RobotModel, (sx, sy): (f64, f64), h: f64) -> Vector3<f64> {
    let k = robot.mass / (robot.time_constant() * robot.time_constant());
    Vector3::new(-k * sx * h, -k * sy * h, robot.weight())
}

/// A sparse linear system of equality and inequality rows, assembled into clarabel's form.
struct Lp {
    /// Unknowns.
    n: usize,
    /// Triplets (row, column, value) of the equality rows, then the inequality rows.
    eq: Vec<(usize, usize, f64)>,
    eq_rhs: Vec<f64>,
    le: Vec<(usize, usize, f64)>,
    le_rhs: Vec<f64>,
    /// Diagonal of P (upper triangle only has the diagonal).
    p_diag: Vec<f64>,
    q: Vec<f64>,
}

impl Lp {
    fn new(n: usize) -> Self {
        Lp {
            n,
            eq: Vec::new(),
            eq_rhs: Vec::new(),
            le: Vec::new(),
            le_rhs: Vec::new(),
            p_diag: vec![0.0; n],
            q: vec![0.0; n],
        }
    }

    fn eq_row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.eq_rhs.len();
        self.eq.extend(
            entries
                .iter()
                .filter(|e| e.1 != 0.0)
                .map(|&(c, v)| (r, c, v)),
        );
        self.eq_rhs.push(rhs);
    }

    fn le_row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.le_rhs.len();
        self.le.extend(
            entries
                .iter()
                .filter(|e| e.1 != 0.0)
                .map(|&(c, v)| (r, c, v)),
        );
        self.le_rhs.push(rhs);
    }

    /// Solves; `Some(x)` when clarabel finds an optimal point (to its tolerance), `None` when it
    /// certifies infeasibility or stops short (a stall counts as infeasible: conservative).
    fn solve(&self) -> Option<Vec<f64>> {
        let m_eq = self.eq_rhs.len();
        let m = m_eq + self.le_rhs.len();
        let mut triplets: Vec<(usize, usize, f64)> = self
            .eq
            .iter()
            .copied()
            .chain(self.le.iter().map(|&(r, c, v)| (r + m_eq, c, v)))
            .collect();
        triplets.sort_by_key(|t| (t.1, t.0));
        let a = csc(m, self.n, &triplets);
        let p_trip: Vec<(usize, usize, f64)> = self
            .p_diag
            .iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .map(|(i, &v)| (i, i, v))
            .collect();
        let p = csc(self.n, self.n, &p_trip);
        let b: Vec<f64> = self.eq_rhs.iter().chain(&self.le_rhs).copied().collect();
        let cones = [
            SupportedConeT::ZeroConeT(m_eq),
            SupportedConeT::NonnegativeConeT(m - m_eq),
        ];
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: 1e-9,
            tol_gap_rel: 1e-9,
            tol_feas: 1e-9,
            ..DefaultSettings::default()
        };
        let run = || {
            let mut solver = DefaultSolver::new(&p, &self.q, &a, &b, &cones, settings).ok()?;
            solver.solve();
            let x = solver.solution.x.clone();
            match solver.solution.status {
                SolverStatus::Solved | SolverStatus::AlmostSolved
                    if x.iter().all(|v| v.is_finite()) =>
                {
                    Some(x)
                }
                _ => None,
            }
        };
        // A panic inside clarabel must not cross into the planner: it reads only locals.
        panic::catch_unwind(AssertUnwindSafe(run)).ok().flatten()
    }
}

/// A CSC matrix from triplets sorted by (column, row).
fn csc(m: usize, n: usize, triplets: &[(usize, usize, f64)]) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(triplets.len());
    let mut nzval = Vec::with_capacity(triplets.len());
    let mut k = 0;
    for col in 0..n {
        colptr.push(rowval.len());
        while k < triplets.len() && triplets[k].1 == col {
            rowval.push(triplets[k].0);
            nzval.push(triplets[k].2);
            k += 1;
        }
    }
    colptr.push(rowval.len());
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

/// Adds corner c's rows: Σ_k G_k w_ck (about `origin`) + (torque terms of u) = (F_c, 0) and
/// A_k w_ck ≤ b_k. `u` is the index of (u_x, u_y) when p is free, `h` the index of h when
/// the corner force is an unknown multiple of h, else `h_value` fixes it.
#[allow(clippy::too_many_arguments)]
fn add_corner(
    lp: &mut Lp,
    robot: &RobotModel,
    contacts: &[WrenchContact],
    origin: &Vector3<f64>,
    corner: (f64, f64),
    first: usize,
    u: Option<usize>,
    h: Option<usize>,
    h_value: f64,
) {
    let blocks: Vec<_> = contacts.iter().map(|c| grasp_block(c, origin)).collect();
    let f = corner_force(robot, corner, h_value);
    let k_h = robot.mass / (robot.time_constant() * robot.time_constant());
    for i in 0..WRENCH_DIM {
        let mut row: Vec<(usize, f64)> = Vec::with_capacity(WRENCH_DIM * contacts.len() + 2);
        for (k, g) in blocks.iter().enumerate() {
            for j in 0..WRENCH_DIM {
                row.push((first + WRENCH_DIM * k + j, g[(i, j)]));
            }
        }
        let mut rhs = if i < 3 { f[i] } else { 0.0 };
        if let Some(hi) = h {
            // F_c,x = −k s_x h, F_c,y = −k s_y h are unknown: move them to the left.
            match i {
                0 => {
                    row.push((hi, k_h * corner.0));
                    rhs = 0.0;
                }
                1 => {
                    row.push((hi, k_h * corner.1));
                    rhs = 0.0;
                }
                _ => {}
            }
        }
        if let Some(ui) = u {
            // − u × F_c with u = (u_x, u_y, 0).
            match i {
                3 => row.push((ui + 1, -f.z)),
                4 => row.push((ui, f.z)),
                5 => {
                    row.push((ui, -f.y));
                    row.push((ui + 1, f.x));
                }
                _ => {}
            }
        }
        lp.eq_row(&row, rhs);
    }
    for (k, c) in contacts.iter().enumerate() {
        let (a, b) = contact_constraints(&c.limits);
        for r in 0..CONSTRAINTS_PER_CONTACT {
            let row: Vec<(usize, f64)> = (0..WRENCH_DIM)
                .map(|j| (first + WRENCH_DIM * k + j, a[r][j]))
                .collect();
            lp.le_row(&row, b[r]);
        }
    }
}

fn check_count(contacts: &[WrenchContact]) -> Result<(), PlacementError> {
    if (1..=MAX_CONTACTS).contains(&contacts.len()) {
        Ok(())
    } else {
        Err(PlacementError::Contacts {
            count: contacts.len(),
        })
    }
}

/// The mean of the contacts' CoP-box centres p_k + R_k (c_k, 0) (world, the middle of each sole
/// or palm), at height `z` (m): the origin o of the placement and its tie-break point.
pub fn support_centre(contacts: &[WrenchContact], z: f64) -> Vector3<f64> {
    let n = contacts.len().max(1) as f64;
    let s: Vector3<f64> = contacts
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
        .sum();
    Vector3::new(s.x / n, s.y / n, z)
}

/// The point of P(h) = {p at height z : h(p) ≥ h} nearest the contacts' centre o at height `z`
/// (the placement's tie-break QP), or `None` when P(h) is empty (m).
pub fn nearest_point_with_margin(
    robot: &RobotModel,
    contacts: &[WrenchContact],
    z: f64,
    h: f64,
) -> Option<Vector3<f64>> {
    if check_count(contacts).is_err() || !h.is_finite() || h < 0.0 {
        return None;
    }
    let o = support_centre(contacts, z);
    let per_corner = WRENCH_DIM * contacts.len();
    let mut lp = Lp::new(2 + 4 * per_corner);
    lp.p_diag[0] = 1.0;
    lp.p_diag[1] = 1.0;
    for (c, &corner) in CORNERS.iter().enumerate() {
        add_corner(
            &mut lp,
            robot,
            contacts,
            &o,
            corner,
            2 + c * per_corner,
            Some(0),
            None,
            h,
        );
    }
    lp.solve().map(|x| Vector3::new(o.x + x[0], o.y + x[1], z))
}

/// The static margin h(p) of the CoM/VRP at `p` (m): one LP, max h such that the four corner
/// wrenches w_d(±h, ±h) are realisable at p. `None` when w_d(0) is not (the stance cannot hold
/// the robot at rest there). At most [`MAX_STATIC_MARGIN`].
pub fn static_margin_at(
    robot: &RobotModel,
    contacts: &[WrenchContact],
    p: &Vector3<f64>,
) -> Option<f64> {
    if check_count(contacts).is_err() || !p.iter().all(|v| v.is_finite()) {
        return None;
    }
    let per_corner = WRENCH_DIM * contacts.len();
    let mut lp = Lp::new(1 + 4 * per_corner);
    lp.q[0] = -1.0;
    for (c, &corner) in CORNERS.iter().enumerate() {
        add_corner(
            &mut lp,
            robot,
            contacts,
            p,
            corner,
            1 + c * per_corner,
            None,
            Some(0),
            0.0,
        );
    }
    lp.le_row(&[(0, -1.0)], 0.0);
    lp.le_row(&[(0, 1.0)], MAX_STATIC_MARGIN);
    lp.solve().map(|x| x[0].clamp(0.0, MAX_STATIC_MARGIN))
}

/// The first limb of `stance` that the CoM at `p` does not reach within its joint limits,
/// with the joint's violation.
fn unreachable_limb(
    robot: &RobotModel,
    stance: &Stance,
    p: &Vector3<f64>,
) -> Option<(Limb, mcdcm_robot::JointViolation)> {
    stance.contacts.iter().find_map(|c| {
        let params = robot.limb(c.limb);
        if LimitCheck::new(params).reaches(p, &c.position) {
            return None;
        }
        let v = inverse_kinematics(p, params, &c.position)
            .violation(params)
            .unwrap_or(mcdcm_robot::JointViolation {
                joint: Joint::D,
                value: (c.position - p - params.joint_offset).norm(),
                limit: params.q_max[2],
            });
        Some((c.limb, v))
    })
}

/// Places the VRP of `stance` at CoM height `z` (m): the point of largest static margin that
/// the limbs reach (see the module docs for the bisection, the tie-break and the reach rule).
pub fn place_vrp(robot: &RobotModel, stance: &Stance, z: f64) -> Result<Placement, PlacementError> {
    let contacts = stance_contacts(robot, stance);
    check_count(&contacts)?;
    let mut solves = 0;
    let mut nearest = |h: f64| {
        solves += 1;
        nearest_point_with_margin(robot, &contacts, z, h)
    };
    let Some(p0) = nearest(0.0) else {
        return Err(PlacementError::NotStatic {
            z,
            weight: robot.weight(),
        });
    };
    // Bracket h*: h_lo feasible (with its point), h_hi infeasible.
    let (mut h_lo, mut p_lo) = (0.0, p0);
    let mut h_hi = 0.05;
    while let Some(p) = nearest(h_hi) {
        (h_lo, p_lo) = (h_hi, p);
        if h_hi >= MAX_STATIC_MARGIN {
            break;
        }
        h_hi = (2.0 * h_hi).min(MAX_STATIC_MARGIN);
    }
    while h_hi - h_lo > MARGIN_TOLERANCE && h_lo < MAX_STATIC_MARGIN {
        let mid = 0.5 * (h_lo + h_hi);
        match nearest(mid) {
            Some(p) => (h_lo, p_lo) = (mid, p),
            None => h_hi = mid,
        }
    }
    let best_margin = h_lo;
    // Reachability: walk back along q(h) towards the centre when p* is out of reach.
    if unreachable_limb(robot, stance, &p_lo).is_some() {
        if let Some((limb, v)) = unreachable_limb(robot, stance, &p0) {
            return Err(PlacementError::Unreachable {
                vrp: [p0.x, p0.y, p0.z],
                limb,
                joint: v.joint,
                value: v.value,
                limit: v.limit,
            });
        }
        let (mut lo, mut p_ok, mut hi) = (0.0, p0, h_lo);
        while hi - lo > MARGIN_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            match nearest(mid) {
                Some(p) if unreachable_limb(robot, stance, &p).is_none() => (lo, p_ok) = (mid, p),
                _ => hi = mid,
            }
        }
        p_lo = p_ok;
    }
    solves += 1;
    let static_margin = static_margin_at(robot, &contacts, &p_lo).unwrap_or(0.0);
    Ok(Placement {
        vrp: p_lo,
        static_margin,
        best_margin,
        solves,
    })
}

/// The VRPs of a stance sequence: `given[i]` where the stance gives one, else placed at
/// [`placement_height`] with `com_height` (m). Identical stances (same contact names at the same
/// height) are placed once, and the margin of a given VRP is computed once per contact set.
/// Also the static margin of every VRP. Errors carry the index of the
/// stance that could not be placed.
pub fn place_vrps(
    robot: &RobotModel,
    stances: &[Stance],
    given: &[Option<Vector3<f64>>],
    com_height: f64,
) -> Result<StanceVrps, (usize, PlacementError)> {
    let mut placed: BTreeMap<(Vec<String>, u64), Placement> = BTreeMap::new();
    let mut margins: BTreeMap<(Vec<String>, [u64; 3]), Option<f64>> = BTreeMap::new();
    let mut out = StanceVrps {
        vrps: Vec::with_capacity(stances.len()),
        auto: Vec::with_capacity(stances.len()),
        static_margins: Vec::with_capacity(stances.len()),
        placements_computed: 0,
    };
    for (i, stance) in stances.iter().enumerate() {
        let mut names: Vec<String> = stance.contacts.iter().map(|c| c.name.clone()).collect();
        names.sort();
        match given.get(i).copied().flatten() {
            Some(v) => {
                let key = (names, [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]);
                let h = *margins.entry(key).or_insert_with(|| {
                    static_margin_at(robot, &stance_contacts(robot, stance), &v)
                });
                out.vrps.push(v);
                out.auto.push(false);
                out.static_margins.push(h);
            }
            None => {
                let z = placement_height(stance, com_height);
                let key = (names, z.to_bits());
                let p = match placed.get(&key) {
                    Some(p) => *p,
                    None => {
                        let p = place_vrp(robot, stance, z).map_err(|e| (i, e))?;
                        out.placements_computed += 1;
                        placed.insert(key, p);
                        p
                    }
                };
                out.vrps.push(p.vrp);
                out.auto.push(true);
                out.static_margins.push(Some(p.static_margin));
            }
        }
    }
    Ok(out)
}

/// The offsets (m) of the four corners of the square of half-width `h`.
pub fn corner_offsets(h: f64) -> [Vector2<f64>; 4] {
    CORNERS.map(|(sx, sy)| Vector2::new(sx * h, sy * h))
}
