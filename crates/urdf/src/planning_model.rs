//! The paper's simplified model (Sec. V, Fig. 3, Table I) derived from a URDF robot.
//!
//! The planner sees a robot as a point mass m at the CoM of an upright body with four RRP
//! limbs: limb i's contact point is (eq. 23)
//!
//! p = x + Δp_i + r(α, β, d),  r = (−d sin α cos β,  d sin β,  −d cos α cos β),
//!
//! feasible for (α, β, d) in a box [q_min, q_max]. From the tree at its nominal posture (base
//! upright at the origin: the description's `body_frame` on the world's axes) this module takes
//! m, the CoM x, each limb's **root** (the origin of its first own joint, or of the description's
//! `root_joint`; Δp_i = root − x) and its nominal (α, β, d) (the nominal contact point relative
//! to the root). On a grid around the nominal point (steps Δα = Δβ, Δd) a flood fill
//! from it solves the limb's real chain for every grid point it can reach through reached
//! neighbours. Reaching a point means: damped least squares over the limb's own joints (the
//! others at the nominal posture), joint limits enforced at every step, warm-started from the
//! neighbour's solution, ends within [`DeriveOptions::position_tolerance`] of it and, for a foot,
//! with the contact frame within [`DeriveOptions::orientation_tolerance`] of its nominal
//! orientation (the sole stays flat; a hand's orientation is not held). The box is then chosen
//! among the boxes around the nominal point whose every grid point was reached: the most
//! **balanced** one, whose smallest span, as a share of the reach along that axis through the
//! nominal point, is largest (ties to the larger volume). (The largest volume alone gave G1's
//! foot a box with 2° of backward reach and Talos's a 4 cm range of d: a product of spans
//! favours whichever axis is cheapest.) So every grid point of the box is reachable by
//! construction; between grid points it is measured: of seeded uniform samples inside the box,
//! the share the chain reaches ([`DerivedLimb::inside`]), and of the grid points the fill
//! reached, the share the box holds ([`DerivedLimb::covered`]).
//!
//! The end-effector speed limit v_max (per axis) is what the joints' URDF velocity limits give
//! along that axis at the nominal posture, Σ_j v_j |e · J_v,j|, capped by the description's
//! `v_max_cap`; a joint without a velocity limit is unbounded, so the cap must bound it. (The
//! smallest over the box would be 0 wherever the box holds a singular posture, e.g. an arm
//! stretched sideways.)
//! Δz_vrp (b = √(Δz_vrp/g)) is the CoM height above the feet's contact points at the nominal
//! posture. Units: m, rad, kg, m/s.

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, Isometry3, UnitQuaternion, Vector3};

use crate::description::{EndEffector, UrdfRobot};
use crate::tree::{Motion, Tree};
use mcdcm_robot::rng::SplitMix64;

/// How the box is found and measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeriveOptions {
    /// Grid step of α and β (rad).
    pub angle_step: f64,
    /// Grid step of d (m).
    pub length_step: f64,
    /// A point is reached when the contact frame ends this close to it (m).
    pub position_tolerance: f64,
    /// A foot's contact frame must end this close to its nominal orientation (rad).
    pub orientation_tolerance: f64,
    /// Iterations of one solve.
    pub max_iterations: usize,
    /// Random samples per limb for each of the two coverage measures.
    pub coverage_samples: usize,
    /// Their seed.
    pub seed: u64,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            angle_step: 5f64.to_radians(),
            length_step: 0.02,
            position_tolerance: 1e-3,
            orientation_tolerance: 1f64.to_radians(),
            max_iterations: 100,
            coverage_samples: 200,
            seed: 1,
        }
    }
}

/// One limb of the derived model.
#[derive(Debug, Clone, PartialEq)]
pub struct DerivedLimb {
    /// `foot_r`, `foot_l`, `hand_r`, `hand_l`.
    pub limb: &'static str,
    /// Δp: the limb's root relative to the CoM, body axes (m).
    pub joint_offset: Vector3<f64>,
    /// (α, β, d) of the nominal contact point (rad, rad, m).
    pub nominal: [f64; 3],
    /// Lower corner of the box (α, β rad; d m).
    pub q_min: [f64; 3],
    /// Upper corner.
    pub q_max: [f64; 3],
    /// End-effector speed limit per axis (m/s).
    pub v_max: Vector3<f64>,
    /// Whether the contact frame's orientation was held (feet).
    pub holds_orientation: bool,
    /// Grid points in the box (each reached).
    pub grid_points: usize,
    /// Solves run for the box (grid points tried, failed ones included).
    pub solves: usize,
    /// Of the random samples inside the box: (reached, tried).
    pub inside: (usize, usize),
    /// Of the grid points the flood fill reached: (inside the box, reached).
    pub covered: (usize, usize),
}

/// The simplified model of a URDF robot.
#[derive(Debug, Clone, PartialEq)]
pub struct DerivedModel {
    /// The robot's name.
    pub name: String,
    /// Total mass (kg).
    pub mass: f64,
    /// Gravity (m/s²).
    pub gravity: f64,
    /// CoM height above the feet's nominal contact points (m).
    pub dz_vrp: f64,
    /// CoM in the base frame at the nominal posture (m).
    pub com: Vector3<f64>,
    /// The limbs, in `END_EFFECTORS` order.
    pub limbs: Vec<DerivedLimb>,
}

/// r(α, β, d) of eq. (23): the contact point relative to the root (m).
pub fn rrp_point(q: [f64; 3]) -> Vector3<f64> {
    let [a, b, d] = q;
    Vector3::new(-d * a.sin() * b.cos(), d * b.sin(), -d * a.cos() * b.cos())
}

/// (α, β, d) of a point t relative to the root: d = ‖t‖, β = asin(t_y / d),
/// α = atan2(−t_x, −t_z).
pub fn rrp_of(t: &Vector3<f64>) -> [f64; 3] {
    let d = t.norm();
    let b = if d > 0.0 {
        (t.y / d).clamp(-1.0, 1.0).asin()
    } else {
        0.0
    };
    [(-t.x).atan2(-t.z), b, d]
}

/// A joint of a limb's chain as the solver needs it.
struct ChainJoint {
    /// Origin in the parent body.
    origin: Isometry3<f64>,
    /// Axis in the body frame.
    axis: Vector3<f64>,
    revolute: bool,
    lower: f64,
    upper: f64,
}

/// Damped least squares over one limb's own joints, on the chain alone: the body above its first
/// joint held at the nominal posture (base at the origin), buffers allocated once.
struct LimbIk {
    /// Pose of the body the chain hangs from.
    top: Isometry3<f64>,
    /// Each chain joint.
    joints: Vec<ChainJoint>,
    /// The contact frame in the last chain body.
    placement: Isometry3<f64>,
    orientation: Option<UnitQuaternion<f64>>,
    q: Vec<f64>,
    poses: Vec<Isometry3<f64>>,
    jacobian: DMatrix<f64>,
    options: DeriveOptions,
}

impl LimbIk {
    fn new(
        tree: &Tree,
        poses: &[Isometry3<f64>],
        e: &EndEffector,
        orientation: Option<UnitQuaternion<f64>>,
        options: &DeriveOptions,
    ) -> LimbIk {
        let first = e.chain[0] + 1;
        let top = poses[tree.bodies[first]
            .parent
            .expect("a chain joint has a parent body")];
        for w in e.chain.windows(2) {
            assert_eq!(
                tree.bodies[w[1] + 1].parent,
                Some(w[0] + 1),
                "a limb's own joints are consecutive"
            );
        }
        assert_eq!(
            e.chain.last().map(|j| j + 1),
            Some(e.body),
            "the contact is in the chain's last body"
        );
        let joints = e
            .chain
            .iter()
            .map(|&j| {
                let joint = tree.bodies[j + 1].joint.as_ref().expect("joint");
                ChainJoint {
                    origin: joint.origin,
                    axis: joint.axis.into_inner(),
                    revolute: joint.motion == Motion::Revolute,
                    lower: joint.lower,
                    upper: joint.upper,
                }
            })
            .collect();
        let n = e.chain.len();
        LimbIk {
            top,
            joints,
            placement: e.placement,
            orientation,
            q: vec![0.0; n],
            poses: vec![Isometry3::identity(); n],
            jacobian: DMatrix::zeros(6, n),
            options: *options,
        }
    }

    /// The contact frame at the chain's values `self.q`, the chain bodies' poses in `poses`.
    fn forward(&mut self) -> Isometry3<f64> {
        let mut pose = self.top;
        for (
            k,
            ChainJoint {
                origin,
                axis,
                revolute,
                ..
            },
        ) in self.joints.iter().enumerate()
        {
            let motion = if *revolute {
                Isometry3::from_parts(
                    nalgebra::Translation3::identity(),
                    UnitQuaternion::from_scaled_axis(axis * self.q[k]),
                )
            } else {
                Isometry3::from_parts(
                    nalgebra::Translation3::from(axis * self.q[k]),
                    UnitQuaternion::identity(),
                )
            };
            pose = pose * origin * motion;
            self.poses[k] = pose;
        }
        pose * self.placement
    }

    /// The contact frame's Jacobian (linear rows, then angular) at the last [`LimbIk::forward`].
    fn fill_jacobian(&mut self, contact: &Vector3<f64>) {
        for (k, ChainJoint { axis, revolute, .. }) in self.joints.iter().enumerate() {
            let a = self.poses[k].rotation * axis;
            let mut column = self.jacobian.column_mut(k);
            if *revolute {
                let o = self.poses[k].translation.vector;
                column
                    .fixed_rows_mut::<3>(0)
                    .copy_from(&a.cross(&(contact - o)));
                column.fixed_rows_mut::<3>(3).copy_from(&a);
            } else {
                column.fixed_rows_mut::<3>(0).copy_from(&a);
                column.fixed_rows_mut::<3>(3).fill(0.0);
            }
        }
    }

    /// The chain's joint values that put the contact frame at `target` (body frame), from
    /// `start`; `None` if the solve ends outside the tolerances. A solve that has not cut its
    /// error by 1 % in 15 iterations stops.
    fn solve(&mut self, target: &Vector3<f64>, start: &[f64]) -> Option<Vec<f64>> {
        self.q.copy_from_slice(start);
        let rows = if self.orientation.is_some() { 6 } else { 3 };
        let mut error = DVector::zeros(rows);
        let (mut best, mut best_at) = (f64::INFINITY, 0);
        for iteration in 0..=self.options.max_iterations {
            let frame = self.forward();
            let ep = target - frame.translation.vector;
            error.fixed_rows_mut::<3>(0).copy_from(&ep);
            let er = self
                .orientation
                .map(|r| (r * frame.rotation.inverse()).scaled_axis());
            if let Some(er) = er {
                error.fixed_rows_mut::<3>(3).copy_from(&er);
            }
            let reached = ep.norm() <= self.options.position_tolerance
                && er.is_none_or(|e| e.norm() <= self.options.orientation_tolerance);
            let size = error.norm();
            if size < 0.99 * best {
                (best, best_at) = (size, iteration);
            }
            if size < 1e-7 || iteration == self.options.max_iterations || iteration > best_at + 15 {
                return reached.then(|| self.q.clone());
            }
            self.fill_jacobian(&frame.translation.vector);
            let j = self.jacobian.rows(0, rows);
            let mut a = j * j.transpose();
            for i in 0..rows {
                a[(i, i)] += 1e-6;
            }
            let chol = a.cholesky()?;
            let mut step = j.transpose() * chol.solve(&error);
            let largest = step.amax();
            if largest > 0.3 {
                step *= 0.3 / largest;
            }
            for (k, ChainJoint { lower, upper, .. }) in self.joints.iter().enumerate() {
                self.q[k] = (self.q[k] + step[k]).clamp(*lower, *upper);
            }
        }
        None
    }
}

/// Bounds the box may grow to: α ∈ [−π, π], β ∈ [−π/2, π/2], d ∈ [Δd, 10 m].
fn model_bounds(options: &DeriveOptions) -> ([f64; 3], [f64; 3]) {
    use std::f64::consts::{FRAC_PI_2, PI};
    (
        [-PI, -FRAC_PI_2, options.length_step],
        [PI, FRAC_PI_2, 10.0],
    )
}

/// Derives the simplified model of `robot` (see the module docs).
pub fn derive_planning_model(robot: &UrdfRobot, options: &DeriveOptions) -> DerivedModel {
    let tree = &robot.tree;
    let poses = tree.body_poses(&robot.upright, &robot.nominal);
    let com = tree.com(&poses);
    let contact = |e: &EndEffector| poses[e.body] * e.placement;
    let feet: Vec<f64> = robot
        .end_effectors
        .iter()
        .filter(|e| e.limb.starts_with("foot"))
        .map(|e| contact(e).translation.z)
        .collect();
    let dz_vrp = com.z - feet.iter().sum::<f64>() / feet.len() as f64;
    // One thread per limb (they share nothing but the tree).
    let limbs = std::thread::scope(|scope| {
        let handles: Vec<_> = robot
            .end_effectors
            .iter()
            .map(|e| scope.spawn(|| derive_limb(robot, e, &poses, &com, options)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a limb's derivation does not panic"))
            .collect()
    });
    DerivedModel {
        name: robot.name.clone(),
        mass: tree.mass(),
        gravity: robot.gravity,
        dz_vrp,
        com,
        limbs,
    }
}

/// One limb of [`derive_planning_model`].
fn derive_limb(
    robot: &UrdfRobot,
    e: &EndEffector,
    poses: &[Isometry3<f64>],
    com: &Vector3<f64>,
    options: &DeriveOptions,
) -> DerivedLimb {
    let tree = &robot.tree;
    let contact = |e: &EndEffector| poses[e.body] * e.placement;
    let root = poses[e.chain[e.root] + 1].translation.vector;
    let nominal_contact = contact(e);
    let orientation = e
        .limb
        .starts_with("foot")
        .then_some(nominal_contact.rotation);
    let mut ik = LimbIk::new(tree, poses, e, orientation, options);
    let nominal_chain: Vec<f64> = e.chain.iter().map(|&j| robot.nominal[j]).collect();
    let nominal = rrp_of(&(nominal_contact.translation.vector - root));
    // The farthest the chain can reach from its root: its rigid segments between joint
    // origins at the nominal posture, plus every prismatic joint's travel.
    let mut previous = poses[e.chain[0] + 1].translation.vector;
    let mut reach = (previous - root).norm();
    for &j in &e.chain[1..] {
        let o = poses[j + 1].translation.vector;
        reach += (o - previous).norm();
        previous = o;
    }
    reach += (nominal_contact.translation.vector - previous).norm();
    for &j in &e.chain {
        let joint = tree.bodies[j + 1].joint.as_ref().expect("joint");
        if joint.motion == Motion::Prismatic {
            reach += joint.upper - joint.lower;
        }
    }
    let grown = grow_box(&mut ik, &root, nominal, &nominal_chain, reach, options);
    let velocity: Vec<f64> = e
        .chain
        .iter()
        .map(|&j| tree.bodies[j + 1].joint.as_ref().expect("joint").velocity)
        .collect();
    let grid_points = grown.solutions.keys().filter(|i| grown.in_box(i)).count();
    // What the joints' velocity limits give along each axis at the nominal posture.
    ik.q.copy_from_slice(&nominal_chain);
    let contact_now = ik.forward().translation.vector;
    ik.fill_jacobian(&contact_now);
    let mut v_max = Vector3::from_fn(|axis, _| {
        (0..e.chain.len())
            .map(|c| {
                let lever = ik.jacobian[(axis, c)].abs();
                // No velocity limit in the URDF: unbounded (a cap must then bound it).
                let limit = if velocity[c] > 0.0 {
                    velocity[c]
                } else {
                    f64::INFINITY
                };
                if lever > 1e-12 { limit * lever } else { 0.0 }
            })
            .sum::<f64>()
    });
    if let Some(cap) = e.v_max_cap {
        for axis in 0..3 {
            v_max[axis] = v_max[axis].min(cap[axis]);
        }
    }
    let (inside, covered) = coverage(&mut ik, &root, &grown, options);
    DerivedLimb {
        limb: e.limb,
        joint_offset: root - com,
        nominal,
        q_min: grown.q_min,
        q_max: grown.q_max,
        v_max,
        holds_orientation: ik.orientation.is_some(),
        grid_points,
        solves: grown.solves,
        inside,
        covered,
    }
}

/// The reachable grid around the nominal point and the box found in it, with the chain's
/// solution at each reachable grid point.
struct Grown {
    nominal: [f64; 3],
    steps: [f64; 3],
    /// The box, in grid indices (inclusive).
    lo: [i32; 3],
    hi: [i32; 3],
    q_min: [f64; 3],
    q_max: [f64; 3],
    solutions: HashMap<[i32; 3], Vec<f64>>,
    solves: usize,
}

impl Grown {
    fn value(&self, index: [i32; 3]) -> [f64; 3] {
        [0, 1, 2].map(|a| self.nominal[a] + index[a] as f64 * self.steps[a])
    }

    /// The grid point of the box nearest to `q`.
    fn nearest(&self, q: [f64; 3]) -> [i32; 3] {
        [0, 1, 2].map(|a| {
            (((q[a] - self.nominal[a]) / self.steps[a]).round() as i32)
                .clamp(self.lo[a], self.hi[a])
        })
    }

    fn in_box(&self, index: &[i32; 3]) -> bool {
        (0..3).all(|a| index[a] >= self.lo[a] && index[a] <= self.hi[a])
    }
}

/// Flood fill from the nominal point over the grid (6-neighbours, each solve warm-started from
/// the neighbour it was reached from), then the largest box around the nominal point whose
/// every grid point was reached.
fn grow_box(
    ik: &mut LimbIk,
    root: &Vector3<f64>,
    nominal: [f64; 3],
    nominal_chain: &[f64],
    reach: f64,
    options: &DeriveOptions,
) -> Grown {
    let steps = [options.angle_step, options.angle_step, options.length_step];
    let (lower, mut upper) = model_bounds(options);
    upper[2] = upper[2].min(reach + options.length_step);
    let extent = [0, 1, 2].map(|a| {
        let lo = -(((nominal[a] - lower[a]) / steps[a] + 1e-9).floor() as i32);
        let hi = ((upper[a] - nominal[a]) / steps[a] + 1e-9).floor() as i32;
        (lo.min(0), hi.max(0))
    });
    let mut g = Grown {
        nominal,
        steps,
        lo: [0; 3],
        hi: [0; 3],
        q_min: nominal,
        q_max: nominal,
        solutions: HashMap::new(),
        solves: 0,
    };
    let mut failed: std::collections::HashSet<[i32; 3]> = std::collections::HashSet::new();
    g.solves += 1;
    match ik.solve(&(root + rrp_point(nominal)), nominal_chain) {
        Some(s) => g.solutions.insert([0; 3], s),
        None => return g,
    };
    let mut queue = std::collections::VecDeque::from([[0i32; 3]]);
    while let Some(from) = queue.pop_front() {
        for dir in 0..6 {
            let (axis, delta) = (dir / 2, if dir % 2 == 0 { -1 } else { 1 });
            let mut index = from;
            index[axis] += delta;
            if index[axis] < extent[axis].0 || index[axis] > extent[axis].1 {
                continue;
            }
            if g.solutions.contains_key(&index) || failed.contains(&index) {
                continue;
            }
            let start = g.solutions[&from].clone();
            g.solves += 1;
            match ik.solve(&(root + rrp_point(g.value(index))), &start) {
                Some(s) => {
                    g.solutions.insert(index, s);
                    queue.push_back(index);
                }
                None => {
                    failed.insert(index);
                }
            }
        }
    }
    let (lo, hi) = largest_box(&g.solutions, extent);
    g.lo = lo;
    g.hi = hi;
    g.q_min = g.value(lo);
    g.q_max = g.value(hi);
    g
}

/// The box [lo, hi] (grid indices, containing 0) of largest volume (the product of its spans;
/// ties to more grid points) whose every grid point is in `reached`. 3-D prefix sums of the
/// points not reached make each slice test O(1).
fn largest_box(
    reached: &HashMap<[i32; 3], Vec<f64>>,
    extent: [(i32, i32); 3],
) -> ([i32; 3], [i32; 3]) {
    let n = [0, 1, 2].map(|a| (extent[a].1 - extent[a].0 + 1) as usize);
    // bad[(i+1, j+1, k+1)] = points not reached in [0, i] × [0, j] × [0, k] (0-based offsets).
    let at = |i: usize, j: usize, k: usize| (i * (n[1] + 1) + j) * (n[2] + 1) + k;
    let mut bad = vec![0u32; (n[0] + 1) * (n[1] + 1) * (n[2] + 1)];
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                let index = [
                    extent[0].0 + i as i32,
                    extent[1].0 + j as i32,
                    extent[2].0 + k as i32,
                ];
                let own = u32::from(!reached.contains_key(&index));
                bad[at(i + 1, j + 1, k + 1)] = own
                    + bad[at(i, j + 1, k + 1)]
                    + bad[at(i + 1, j, k + 1)]
                    + bad[at(i + 1, j + 1, k)]
                    - bad[at(i, j, k + 1)]
                    - bad[at(i, j + 1, k)]
                    - bad[at(i + 1, j, k)]
                    + bad[at(i, j, k)];
            }
        }
    }
    // Points not reached in [i0, i1] × [j0, j1] × {k} (offsets, inclusive).
    let slice = |i0: usize, i1: usize, j0: usize, j1: usize, k: usize| {
        let s = |k: usize| {
            bad[at(i1 + 1, j1 + 1, k)] + bad[at(i0, j0, k)]
                - bad[at(i0, j1 + 1, k)]
                - bad[at(i1 + 1, j0, k)]
        };
        s(k + 1) - s(k)
    };
    let origin = [0, 1, 2].map(|a| (-extent[a].0) as usize);
    // The reach along each axis through the nominal point: the run of reached grid points on
    // that line (in steps), which normalizes each span below.
    let reach = [0, 1, 2].map(|a| {
        let on = |i: i32| {
            let mut index = [0i32; 3];
            index[a] = i;
            reached.contains_key(&index)
        };
        let (mut lo, mut hi) = (0, 0);
        while lo > extent[a].0 && on(lo - 1) {
            lo -= 1;
        }
        while hi < extent[a].1 && on(hi + 1) {
            hi += 1;
        }
        ((hi - lo) as f64).max(1.0)
    });
    let mut best = (0.0f64, 0.0f64, origin, origin);
    for i0 in (0..=origin[0]).rev() {
        for i1 in origin[0]..n[0] {
            if slice(i0, i1, origin[1], origin[1], origin[2]) > 0 {
                break;
            }
            for j0 in (0..=origin[1]).rev() {
                if slice(i0, i1, j0, origin[1], origin[2]) > 0 {
                    break;
                }
                for j1 in origin[1]..n[1] {
                    if slice(i0, i1, j0, j1, origin[2]) > 0 {
                        break;
                    }
                    let mut k0 = origin[2];
                    while k0 > 0 && slice(i0, i1, j0, j1, k0 - 1) == 0 {
                        k0 -= 1;
                    }
                    let mut k1 = origin[2];
                    while k1 + 1 < n[2] && slice(i0, i1, j0, j1, k1 + 1) == 0 {
                        k1 += 1;
                    }
                    let spans = [i1 - i0, j1 - j0, k1 - k0];
                    // Balanced: the smallest share of its axis's reach any span has, then the
                    // volume (see the module docs).
                    let share = (0..3)
                        .map(|a| spans[a] as f64 / reach[a])
                        .fold(f64::INFINITY, f64::min);
                    let volume = spans.iter().map(|&v| v as f64).product::<f64>();
                    if (share, volume) > (best.0, best.1) {
                        best = (share, volume, [i0, j0, k0], [i1, j1, k1]);
                    }
                }
            }
        }
    }
    let (_, _, lo, hi) = best;
    (
        [0, 1, 2].map(|a| extent[a].0 + lo[a] as i32),
        [0, 1, 2].map(|a| extent[a].0 + hi[a] as i32),
    )
}

/// The two coverage measures of the module docs: ((reached, tried) of random points inside the
/// box, (inside the box, reached) of the grid points the flood fill reached).
fn coverage(
    ik: &mut LimbIk,
    root: &Vector3<f64>,
    g: &Grown,
    options: &DeriveOptions,
) -> ((usize, usize), (usize, usize)) {
    let mut rng = SplitMix64::new(options.seed);
    let mut inside = (0, 0);
    for _ in 0..options.coverage_samples {
        let q = [0, 1, 2].map(|a| g.q_min[a] + (g.q_max[a] - g.q_min[a]) * rng.uniform());
        let start = g.solutions[&g.nearest(q)].clone();
        inside.1 += 1;
        if ik.solve(&(root + rrp_point(q)), &start).is_some() {
            inside.0 += 1;
        }
    }
    let held = g.solutions.keys().filter(|i| g.in_box(i)).count();
    (inside, (held, g.solutions.len()))
}

/// Writes `model` as a planning-model robot file (the format of `scenarios/robots/toro.yaml`,
/// `docs/scenario-format.md`), the contact limits from `robot`'s description, with a header that
/// says where it comes from and how conservative each limb's box measured. Errors if a limb has
/// no usable speed limit along an axis (unbounded: no velocity limit and no `v_max_cap`; or 0:
/// the nominal posture cannot move the contact that way).
pub fn planning_model_yaml(model: &DerivedModel, robot: &UrdfRobot) -> Result<String, String> {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {}: the simplified planning model (Sec. V, Table I's form), derived by `mcdcm robot`",
        model.name
    );
    let _ = writeln!(
        s,
        "# from {} and its URDF {}",
        robot.description.display(),
        robot.urdf_source
    );
    let _ = writeln!(
        s,
        "# at the nominal posture (docs/urdf-robots.md). SI units; angles in degrees where the key ends in _deg."
    );
    let _ = writeln!(
        s,
        "# Each box: every grid point reached by the limb's chain; measured between them:"
    );
    for l in &model.limbs {
        let _ = writeln!(
            s,
            "#   {}: {} of {} random points inside reached, {} of {} reached points around it inside ({} grid points{})",
            l.limb,
            l.inside.0,
            l.inside.1,
            l.covered.0,
            l.covered.1,
            l.grid_points,
            if l.holds_orientation {
                ", sole held flat"
            } else {
                ", orientation free"
            }
        );
    }
    let _ = writeln!(s, "name: {}", model.name);
    let _ = writeln!(s, "mass: {}", model.mass);
    let _ = writeln!(s, "gravity: {}", model.gravity);
    let _ = writeln!(s, "dz_vrp: {}", model.dz_vrp);
    let _ = writeln!(s, "limbs:");
    for (l, e) in model.limbs.iter().zip(&robot.end_effectors) {
        for (axis, v) in ["x", "y", "z"].iter().zip(l.v_max.iter()) {
            if v.is_infinite() {
                return Err(format!(
                    "{}: no speed limit along {axis}: a joint of its chain has no velocity limit in the URDF; set end_effectors.{}.v_max_cap",
                    l.limb, l.limb
                ));
            }
            if *v < 1e-3 {
                return Err(format!(
                    "{}: v_max along {axis} is {v:e} m/s: at the nominal posture the chain cannot move its contact that way (a singular posture, or no joint for it); choose a nominal posture where it can",
                    l.limb
                ));
            }
        }
        let o = l.joint_offset;
        let _ = writeln!(s, "  {}:", l.limb);
        let _ = writeln!(s, "    joint_offset: [{}, {}, {}]", o.x, o.y, o.z);
        let _ = writeln!(
            s,
            "    q_min: {{alpha_deg: {}, beta_deg: {}, d: {}}}",
            l.q_min[0].to_degrees(),
            l.q_min[1].to_degrees(),
            l.q_min[2]
        );
        let _ = writeln!(
            s,
            "    q_max: {{alpha_deg: {}, beta_deg: {}, d: {}}}",
            l.q_max[0].to_degrees(),
            l.q_max[1].to_degrees(),
            l.q_max[2]
        );
        let _ = writeln!(
            s,
            "    v_max: [{}, {}, {}]",
            l.v_max.x, l.v_max.y, l.v_max.z
        );
        let _ = writeln!(s, "    mu: {}", e.mu);
        let _ = writeln!(s, "    fz_min: {}", e.fz_min);
        let _ = writeln!(s, "    fz_max: {}", e.fz_max);
        let _ = writeln!(s, "    tau_z_max: {}", e.tau_z_max);
        let _ = writeln!(s, "    cop_min: [{}, {}]", e.cop_min[0], e.cop_min[1]);
        let _ = writeln!(s, "    cop_max: [{}, {}]", e.cop_max[0], e.cop_max[1]);
    }
    Ok(s)
}
