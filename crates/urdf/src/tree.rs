//! The rigid-body tree of a URDF below a floating base: one body per movable joint, links joined
//! by fixed (or locked) joints merged into the body they hang from, and a frame for every link.
//!
//! Bodies are numbered depth-first from the base (body 0), children in the file's joint order,
//! so a body's parent has a smaller number; joint j moves body j + 1. A merged link's mass
//! properties are added to its body's with the parallel-axis theorem:
//!
//! m = m₁ + m₂,  c = (m₁ c₁ + m₂ c₂) / m,  I = Σᵢ Iᵢ + mᵢ (‖dᵢ‖² 𝟙 − dᵢ dᵢᵀ),  dᵢ = cᵢ − c,
//!
//! each Iᵢ about its own CoM in the body's axes. A locked joint is fixed at its given value.

use std::collections::HashMap;
use std::path::PathBuf;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{UrdfError, UrdfErrorKind};
use crate::read::{Joint, JointType, Urdf};

/// How a tree joint moves its body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// About the axis (rad).
    Revolute,
    /// Along the axis (m).
    Prismatic,
}

/// A movable joint of the tree: it places its body in the parent body's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeJoint {
    /// The URDF joint's name.
    pub name: String,
    /// Revolute (revolute and continuous joints) or prismatic.
    pub motion: Motion,
    /// A URDF `continuous` joint: no position limits.
    pub continuous: bool,
    /// The body's frame in the parent body's frame at q = 0 (fixed offsets merged in).
    pub origin: Isometry3<f64>,
    /// Axis in the body frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Position limits (rad or m); ±∞ for a continuous joint.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
    /// Effort limit (N·m or N), 0 if the file gives none.
    pub effort: f64,
    /// Velocity limit (rad/s or m/s), 0 if the file gives none.
    pub velocity: f64,
    /// Whether the file makes it mimic another joint (treated as independent here).
    pub mimic: bool,
}

impl TreeJoint {
    /// The joint's own motion at position `q`: the body's frame in the joint's origin frame.
    pub fn motion_at(&self, q: f64) -> Isometry3<f64> {
        match self.motion {
            Motion::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, q),
            ),
            Motion::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * q),
                UnitQuaternion::identity(),
            ),
        }
    }
}

/// A rigid body of the tree with the mass properties of every link merged into it.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The URDF link whose frame is the body's frame.
    pub link: String,
    /// Parent body; `None` for the base.
    pub parent: Option<usize>,
    /// The joint that moves it; `None` for the base.
    pub joint: Option<TreeJoint>,
    /// Mass (kg).
    pub mass: f64,
    /// CoM in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the CoM in the body's axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Body {
    fn add(&mut self, mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) {
        let total = self.mass + mass;
        if total <= 0.0 {
            return;
        }
        let c = (self.com * self.mass + com * mass) / total;
        let shift = |m: f64, d: Vector3<f64>| {
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
        };
        self.inertia += inertia + shift(self.mass, self.com - c) + shift(mass, com - c);
        self.mass = total;
        self.com = c;
    }
}

/// A URDF link's frame: the body it belongs to and its placement in the body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The link's name.
    pub link: String,
    /// The body it is part of.
    pub body: usize,
    /// Its frame in the body frame.
    pub placement: Isometry3<f64>,
}

/// The tree of rigid bodies below a floating base.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree {
    /// `<robot name>`.
    pub name: String,
    /// The URDF it was built from.
    pub file: PathBuf,
    /// Bodies, depth-first from the base (index 0).
    pub bodies: Vec<Body>,
    /// Every link at or below the base, in visiting order.
    pub frames: Vec<Frame>,
    /// Joints merged away: the file's fixed joints below the base, then the locked ones.
    pub merged: Vec<String>,
}

impl Tree {
    /// The tree of `urdf` below `base` (its root link when `None`), with the joints of `locked`
    /// fixed at their values (rad or m).
    ///
    /// The base must be the file's root, or hang from it by a `floating` joint; every link not
    /// below it must be massless (a `world` link, for one). Errors name the element at fault.
    pub fn new(
        urdf: &Urdf,
        base: Option<&str>,
        locked: &[(String, f64)],
    ) -> Result<Tree, UrdfError> {
        let file = urdf.file.as_path();
        let at_joint = |j: &Joint, kind| UrdfError::at(file, Some((j.line, 1)), kind);
        let link_line = |name: &str| {
            urdf.links
                .iter()
                .find(|l| l.name == name)
                .map(|l| (l.line, 1))
        };
        let mut parent_joint: HashMap<&str, &Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&Joint>> = HashMap::new();
        for j in &urdf.joints {
            if let Some(other) = parent_joint.insert(j.child.as_str(), j) {
                return Err(at_joint(
                    j,
                    UrdfErrorKind::NotATree {
                        link: j.child.clone(),
                        message: format!(
                            "is the child of joints \"{}\" and \"{}\"",
                            other.name, j.name
                        ),
                    },
                ));
            }
            children.entry(j.parent.as_str()).or_default().push(j);
        }
        let base = match base {
            Some(b) => {
                if !urdf.links.iter().any(|l| l.name == b) {
                    return Err(UrdfError::at(
                        file,
                        None,
                        UrdfErrorKind::BadBase {
                            link: b.to_string(),
                            message: "the file has no such link".into(),
                        },
                    ));
                }
                b.to_string()
            }
            None => {
                let roots: Vec<&str> = urdf
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .filter(|l| !parent_joint.contains_key(l))
                    .collect();
                match roots.as_slice() {
                    [one] => one.to_string(),
                    _ => {
                        return Err(UrdfError::at(
                            file,
                            None,
                            UrdfErrorKind::NotATree {
                                link: roots.join("\", \""),
                                message: format!(
                                    "{} links have no parent joint; name the base",
                                    roots.len()
                                ),
                            },
                        ));
                    }
                }
            }
        };
        if let Some(j) = parent_joint.get(base.as_str())
            && j.kind != JointType::Floating
        {
            return Err(at_joint(
                j,
                UrdfErrorKind::BadBase {
                    link: base.clone(),
                    message: format!(
                        "hangs from joint \"{}\", which is not `floating`: the base must be the file's root or float",
                        j.name
                    ),
                },
            ));
        }
        for lock in locked {
            let Some(j) = urdf.joints.iter().find(|j| j.name == lock.0) else {
                return Err(UrdfError::at(
                    file,
                    None,
                    UrdfErrorKind::BadLock {
                        joint: lock.0.clone(),
                        message: "the file has no such joint".into(),
                    },
                ));
            };
            let bad = |message: String| {
                at_joint(
                    j,
                    UrdfErrorKind::BadLock {
                        joint: lock.0.clone(),
                        message,
                    },
                )
            };
            match j.kind {
                JointType::Fixed | JointType::Floating => {
                    return Err(bad(
                        format!("it is {:?}, not movable", j.kind).to_lowercase()
                    ));
                }
                JointType::Revolute | JointType::Prismatic => {
                    let l = j.limit.expect("read_urdf requires limits");
                    if !(l.lower..=l.upper).contains(&lock.1) {
                        return Err(bad(format!(
                            "value {} is outside its limits [{}, {}]",
                            lock.1, l.lower, l.upper
                        )));
                    }
                }
                JointType::Continuous => {}
            }
            if !lock.1.is_finite() {
                return Err(bad(format!("value {} is not finite", lock.1)));
            }
        }
        let mut tree = Tree {
            name: urdf.name.clone(),
            file: urdf.file.clone(),
            bodies: vec![Body {
                link: base.clone(),
                parent: None,
                joint: None,
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: Matrix3::zeros(),
            }],
            frames: Vec::new(),
            merged: Vec::new(),
        };
        let mut locked_used = Vec::new();
        // Depth-first, children in file order: an explicit stack of links to visit, each in
        // the body it belongs to (or in a new body, made when it is visited, so that bodies
        // are numbered in visiting order).
        let mut stack = vec![(base.as_str(), Place::In(0, Isometry3::identity()))];
        let mut seen: HashMap<&str, ()> = HashMap::new();
        while let Some((link, place)) = stack.pop() {
            let (body, placement) = match place {
                Place::In(body, placement) => (body, placement),
                Place::New(parent, joint) => {
                    tree.bodies.push(Body {
                        link: link.to_string(),
                        parent: Some(parent),
                        joint: Some(joint),
                        mass: 0.0,
                        com: Vector3::zeros(),
                        inertia: Matrix3::zeros(),
                    });
                    (tree.bodies.len() - 1, Isometry3::identity())
                }
            };
            if seen.insert(link, ()).is_some() {
                return Err(UrdfError::at(
                    file,
                    link_line(link),
                    UrdfErrorKind::NotATree {
                        link: link.to_string(),
                        message: "is reached twice (a cycle)".into(),
                    },
                ));
            }
            let l = urdf
                .links
                .iter()
                .find(|l| l.name == link)
                .expect("read_urdf checks every joint's links");
            if let Some(i) = &l.inertial {
                let r = placement.rotation.to_rotation_matrix();
                tree.bodies[body].add(
                    i.mass,
                    (placement * Point3::from(i.com)).coords,
                    r.matrix() * i.inertia * r.matrix().transpose(),
                );
            }
            tree.frames.push(Frame {
                link: link.to_string(),
                body,
                placement,
            });
            let mut next = Vec::new();
            for j in children.get(link).map(Vec::as_slice).unwrap_or(&[]) {
                let motion = match j.kind {
                    JointType::Revolute | JointType::Continuous => Motion::Revolute,
                    JointType::Prismatic => Motion::Prismatic,
                    JointType::Fixed => {
                        tree.merged.push(j.name.clone());
                        next.push((j.child.as_str(), Place::In(body, placement * j.origin)));
                        continue;
                    }
                    JointType::Floating => {
                        return Err(at_joint(
                            j,
                            UrdfErrorKind::NotATree {
                                link: j.child.clone(),
                                message: format!(
                                    "hangs from the floating joint \"{}\" below the base: only the base may float",
                                    j.name
                                ),
                            },
                        ));
                    }
                };
                let (lower, upper) = match (j.kind, j.limit) {
                    (JointType::Continuous, _) => (f64::NEG_INFINITY, f64::INFINITY),
                    (_, Some(l)) => (l.lower, l.upper),
                    (_, None) => unreachable!("read_urdf requires limits"),
                };
                let joint = TreeJoint {
                    name: j.name.clone(),
                    motion,
                    continuous: j.kind == JointType::Continuous,
                    origin: placement * j.origin,
                    axis: j.axis,
                    lower,
                    upper,
                    effort: j.limit.map_or(0.0, |l| l.effort),
                    velocity: j.limit.map_or(0.0, |l| l.velocity),
                    mimic: j.mimic.is_some(),
                };
                if let Some((_, value)) = locked.iter().find(|(n, _)| n == &j.name) {
                    locked_used.push(j.name.clone());
                    let p = joint.origin * joint.motion_at(*value);
                    next.push((j.child.as_str(), Place::In(body, p)));
                } else {
                    next.push((j.child.as_str(), Place::New(body, joint)));
                }
            }
            // Pushed in reverse, so that they are visited in file order.
            stack.extend(next.into_iter().rev());
        }
        tree.merged.extend(locked_used.iter().cloned());
        for lock in locked {
            if !locked_used.contains(&lock.0) {
                return Err(UrdfError::at(
                    file,
                    None,
                    UrdfErrorKind::BadLock {
                        joint: lock.0.clone(),
                        message: format!("it is not below the base \"{base}\""),
                    },
                ));
            }
        }
        for l in &urdf.links {
            if !seen.contains_key(l.name.as_str())
                && let Some(i) = &l.inertial
                && i.mass > 0.0
            {
                return Err(UrdfError::at(
                    file,
                    Some((l.line, 1)),
                    UrdfErrorKind::BadBase {
                        link: base.clone(),
                        message: format!(
                            "link \"{}\" ({} kg) is not below it: every link outside the base's tree must be massless",
                            l.name, i.mass
                        ),
                    },
                ));
            }
        }
        Ok(tree)
    }
}

/// Where a link to visit goes: into an existing body at a placement, or into a new body moved
/// by a joint from a parent body.
enum Place {
    In(usize, Isometry3<f64>),
    New(usize, TreeJoint),
}
