//! Reading a URDF into plain data: links with their inertial and collision elements, joints with
//! their frames, axes and limits. Visual elements, materials, transmissions and simulator
//! extensions (`<gazebo>`) are skipped. Every number is checked as it is read; an error names
//! the file, the line and column of the element and the attribute.
//!
//! Conventions (the URDF specification's): `origin rpy` is roll, pitch, yaw about the fixed
//! x, y, z axes, R = R_z(yaw) R_y(pitch) R_x(roll); a joint's `origin` places the child link's
//! frame in the parent link's frame at q = 0, and the joint moves the child about (revolute,
//! continuous) or along (prismatic) `axis`, given in the child frame (default x); an inertial's
//! `inertia` is about the CoM `origin xyz`, in the axes of `origin rpy`. Units: m, rad, kg,
//! kg·m², N, N·m, m/s, rad/s.

use std::io::Read;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use roxmltree::Node;

use crate::error::{UrdfError, UrdfErrorKind};

/// Largest URDF read (bytes): 64 MiB.
pub const MAX_URDF_BYTES: u64 = 64 * 1024 * 1024;

/// A URDF as written: links and joints in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Urdf {
    /// `<robot name>`.
    pub name: String,
    /// The file it was read from (for messages).
    pub file: PathBuf,
    /// The links, in file order.
    pub links: Vec<Link>,
    /// The joints, in file order.
    pub joints: Vec<Joint>,
}

/// A `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// Line (1-based) of its element.
    pub line: u32,
    /// Its mass properties; `None` for a link without `<inertial>` (massless).
    pub inertial: Option<Inertial>,
    /// Its collision shapes.
    pub collisions: Vec<Collision>,
}

/// Mass properties of a link, in the link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// CoM in the link frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the CoM, in the link frame's axes (kg·m²): the file's tensor
    /// rotated by `origin rpy`.
    pub inertia: Matrix3<f64>,
}

/// A `<collision>` shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Its pose in the link frame.
    pub origin: Isometry3<f64>,
    /// Its geometry.
    pub geometry: Geometry,
}

/// A URDF geometry.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box of full side lengths `size` (m), centred on its origin.
    Box {
        /// Side lengths (m).
        size: Vector3<f64>,
    },
    /// A sphere (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along its z axis (m).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A mesh file: not read (contacts use primitives and the description's soles and palms).
    Mesh {
        /// `filename` as written.
        filename: String,
    },
}

/// How a joint moves its child.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    /// A rotation about the axis within `[lower, upper]`.
    Revolute,
    /// A rotation about the axis without limits.
    Continuous,
    /// A translation along the axis within `[lower, upper]`.
    Prismatic,
    /// No motion.
    Fixed,
    /// Six degrees of freedom: accepted only as the joint above the floating base.
    Floating,
}

/// A joint's `<limit>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// Lower position limit (rad or m); 0 when not written.
    pub lower: f64,
    /// Upper position limit (rad or m); 0 when not written.
    pub upper: f64,
    /// Effort limit (N·m or N).
    pub effort: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
}

/// A joint's `<mimic>`: q = multiplier · q_joint + offset.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The joint it follows.
    pub joint: String,
    /// Multiplier (default 1).
    pub multiplier: f64,
    /// Offset (rad or m, default 0).
    pub offset: f64,
}

/// A `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its name.
    pub name: String,
    /// Line (1-based) of its element.
    pub line: u32,
    /// Its type.
    pub kind: JointType,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// The child frame in the parent frame at q = 0.
    pub origin: Isometry3<f64>,
    /// Axis in the child frame (unit; the file's, normalised).
    pub axis: Unit<Vector3<f64>>,
    /// Limits, if written (revolute and prismatic joints must have them).
    pub limit: Option<Limit>,
    /// `<mimic>`, if written. The tree treats a mimic joint as independent (as Pinocchio does
    /// unless told otherwise); lock it in the robot description to hold it.
    pub mimic: Option<Mimic>,
}

/// Reads and parses the URDF at `path` (at most [`MAX_URDF_BYTES`]).
pub fn read_urdf(path: &Path) -> Result<Urdf, UrdfError> {
    let io = |e: std::io::Error| {
        UrdfError::at(
            path,
            None,
            UrdfErrorKind::Io {
                message: e.to_string(),
            },
        )
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_URDF_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_URDF_BYTES {
        return Err(UrdfError::at(
            path,
            None,
            UrdfErrorKind::TooLarge {
                limit_bytes: MAX_URDF_BYTES,
            },
        ));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        UrdfError::at(
            path,
            None,
            UrdfErrorKind::Xml {
                message: format!("not UTF-8: {e}"),
            },
        )
    })?;
    parse_urdf(&text, path)
}

/// Parses URDF `text`; `path` names it in errors.
pub fn parse_urdf(text: &str, path: &Path) -> Result<Urdf, UrdfError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        let p = e.pos();
        UrdfError::at(
            path,
            Some((p.row, p.col)),
            UrdfErrorKind::Xml {
                message: e.to_string(),
            },
        )
    })?;
    let r = Reader { doc: &doc, path };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(r.err(
            root,
            UrdfErrorKind::NotARobot {
                found: root.tag_name().name().to_string(),
            },
        ));
    }
    let name = root.attribute("name").unwrap_or("").to_string();
    let mut links: Vec<Link> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => {
                let link = r.link(node)?;
                if links.iter().any(|l| l.name == link.name) {
                    return Err(r.err(
                        node,
                        UrdfErrorKind::Duplicate {
                            what: "link",
                            name: link.name,
                        },
                    ));
                }
                links.push(link);
            }
            "joint" => {
                let joint = r.joint(node)?;
                if joints.iter().any(|j| j.name == joint.name) {
                    return Err(r.err(
                        node,
                        UrdfErrorKind::Duplicate {
                            what: "joint",
                            name: joint.name,
                        },
                    ));
                }
                joints.push(joint);
            }
            _ => {}
        }
    }
    for (node, joint) in root
        .children()
        .filter(|n| n.is_element() && n.tag_name().name() == "joint")
        .zip(&joints)
    {
        for link in [&joint.parent, &joint.child] {
            if !links.iter().any(|l| &l.name == link) {
                return Err(r.err(
                    node,
                    UrdfErrorKind::UnknownLink {
                        joint: joint.name.clone(),
                        link: link.clone(),
                    },
                ));
            }
        }
    }
    Ok(Urdf {
        name,
        file: path.to_path_buf(),
        links,
        joints,
    })
}

struct Reader<'a, 'input> {
    doc: &'a roxmltree::Document<'input>,
    path: &'a Path,
}

impl Reader<'_, '_> {
    fn pos(&self, node: Node) -> (u32, u32) {
        let p = self.doc.text_pos_at(node.range().start);
        (p.row, p.col)
    }

    fn err(&self, node: Node, kind: UrdfErrorKind) -> UrdfError {
        UrdfError::at(self.path, Some(self.pos(node)), kind)
    }

    fn name(&self, node: Node, what: &str) -> Result<String, UrdfError> {
        node.attribute("name").map(str::to_string).ok_or_else(|| {
            self.err(
                node,
                UrdfErrorKind::MissingAttribute {
                    element: what.to_string(),
                    attribute: "name",
                },
            )
        })
    }

    fn child<'n, 'i>(&self, node: Node<'n, 'i>, name: &str) -> Option<Node<'n, 'i>> {
        node.children()
            .find(|n| n.is_element() && n.tag_name().name() == name)
    }

    fn required<'n, 'i>(
        &self,
        node: Node<'n, 'i>,
        name: &'static str,
        owner: &str,
    ) -> Result<Node<'n, 'i>, UrdfError> {
        self.child(node, name).ok_or_else(|| {
            self.err(
                node,
                UrdfErrorKind::MissingElement {
                    parent: owner.to_string(),
                    element: name,
                },
            )
        })
    }

    /// `N` whitespace-separated finite numbers of `attribute`, or `default` when it is absent.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attribute: &'static str,
        owner: &str,
        default: Option<[f64; N]>,
    ) -> Result<[f64; N], UrdfError> {
        let Some(text) = node.attribute(attribute) else {
            return default.ok_or_else(|| {
                self.err(
                    node,
                    UrdfErrorKind::MissingAttribute {
                        element: format!("{owner} {}", node.tag_name().name()),
                        attribute,
                    },
                )
            });
        };
        let bad = || {
            self.err(
                node,
                UrdfErrorKind::BadNumber {
                    element: format!("{owner} {}", node.tag_name().name()),
                    attribute,
                    value: text.to_string(),
                    expected: N,
                },
            )
        };
        let mut out = [0.0; N];
        let mut words = text.split_whitespace();
        for v in out.iter_mut() {
            *v = words
                .next()
                .and_then(|w| w.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(bad)?;
        }
        if words.next().is_some() {
            return Err(bad());
        }
        Ok(out)
    }

    fn number(
        &self,
        node: Node,
        attribute: &'static str,
        owner: &str,
        default: Option<f64>,
    ) -> Result<f64, UrdfError> {
        Ok(self.numbers::<1>(node, attribute, owner, default.map(|d| [d]))?[0])
    }

    /// An optional `<origin>` child: identity when absent.
    fn origin(&self, node: Node, owner: &str) -> Result<Isometry3<f64>, UrdfError> {
        let Some(o) = self.child(node, "origin") else {
            return Ok(Isometry3::identity());
        };
        let xyz = self.numbers::<3>(o, "xyz", owner, Some([0.0; 3]))?;
        let rpy = self.numbers::<3>(o, "rpy", owner, Some([0.0; 3]))?;
        Ok(Isometry3::from_parts(
            Translation3::new(xyz[0], xyz[1], xyz[2]),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(
                rpy[0], rpy[1], rpy[2],
            )),
        ))
    }

    fn invalid(&self, node: Node, owner: &str, message: String) -> UrdfError {
        self.err(
            node,
            UrdfErrorKind::Invalid {
                element: owner.to_string(),
                message,
            },
        )
    }

    fn link(&self, node: Node) -> Result<Link, UrdfError> {
        let name = self.name(node, "link")?;
        let owner = format!("link \"{name}\"");
        let inertial = match self.child(node, "inertial") {
            None => None,
            Some(i) => Some(self.inertial(i, &owner)?),
        };
        let mut collisions = Vec::new();
        for c in node
            .children()
            .filter(|n| n.is_element() && n.tag_name().name() == "collision")
        {
            let owner = format!("{owner} collision");
            let origin = self.origin(c, &owner)?;
            let g = self.required(c, "geometry", &owner)?;
            let Some(shape) = g.children().find(|n| n.is_element()) else {
                return Err(self.err(
                    g,
                    UrdfErrorKind::MissingElement {
                        parent: owner,
                        element: "box|sphere|cylinder|mesh",
                    },
                ));
            };
            let positive = |v: f64, what: &str| {
                if v > 0.0 {
                    Ok(v)
                } else {
                    Err(self.invalid(shape, &owner, format!("{what} {v} is not positive")))
                }
            };
            let geometry = match shape.tag_name().name() {
                "box" => {
                    let s = self.numbers::<3>(shape, "size", &owner, None)?;
                    for v in s {
                        positive(v, "box side")?;
                    }
                    Geometry::Box {
                        size: Vector3::from(s),
                    }
                }
                "sphere" => Geometry::Sphere {
                    radius: positive(self.number(shape, "radius", &owner, None)?, "radius")?,
                },
                "cylinder" => Geometry::Cylinder {
                    radius: positive(self.number(shape, "radius", &owner, None)?, "radius")?,
                    length: positive(self.number(shape, "length", &owner, None)?, "length")?,
                },
                "mesh" => Geometry::Mesh {
                    filename: shape.attribute("filename").unwrap_or("").to_string(),
                },
                other => {
                    return Err(self.invalid(
                        shape,
                        &owner,
                        format!("geometry <{other}> is not box, sphere, cylinder or mesh"),
                    ));
                }
            };
            collisions.push(Collision { origin, geometry });
        }
        Ok(Link {
            line: self.pos(node).0,
            name,
            inertial,
            collisions,
        })
    }

    fn inertial(&self, node: Node, owner: &str) -> Result<Inertial, UrdfError> {
        let owner = format!("{owner} inertial");
        let origin = self.origin(node, &owner)?;
        let m = self.required(node, "mass", &owner)?;
        let mass = self.number(m, "value", &owner, None)?;
        if mass < 0.0 {
            return Err(self.invalid(m, &owner, format!("mass {mass} kg is negative")));
        }
        let i = self.required(node, "inertia", &owner)?;
        let mut v = [0.0; 6];
        for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
            .into_iter()
            .enumerate()
        {
            v[k] = self.number(i, a, &owner, None)?;
        }
        let [ixx, ixy, ixz, iyy, iyz, izz] = v;
        let tensor = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        // A rigid body's principal moments are ≥ 0 and each at most the sum of the other two.
        let e = tensor.symmetric_eigenvalues();
        let scale = e.amax().max(f64::MIN_POSITIVE);
        // Relative, with a floor far below any real link's (1e-15 kg·m²), so that a massless
        // link's rounding-level tensor passes.
        let tol = 1e-9 * scale + 1e-15;
        let (a, b, c) = (e[0], e[1], e[2]);
        if a < -tol || b < -tol || c < -tol || a > b + c + tol || b > a + c + tol || c > a + b + tol
        {
            return Err(self.invalid(
                i,
                &owner,
                format!(
                    "principal moments {a:e}, {b:e}, {c:e} kg·m² are no rigid body's (each must be ≥ 0 and at most the sum of the other two)"
                ),
            ));
        }
        let r = origin.rotation.to_rotation_matrix();
        Ok(Inertial {
            mass,
            com: origin.translation.vector,
            inertia: r.matrix() * tensor * r.matrix().transpose(),
        })
    }

    fn joint(&self, node: Node) -> Result<Joint, UrdfError> {
        let name = self.name(node, "joint")?;
        let owner = format!("joint \"{name}\"");
        let kind_text = node.attribute("type").ok_or_else(|| {
            self.err(
                node,
                UrdfErrorKind::MissingAttribute {
                    element: owner.clone(),
                    attribute: "type",
                },
            )
        })?;
        let kind = match kind_text {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            other => {
                return Err(self.err(
                    node,
                    UrdfErrorKind::UnknownJointType {
                        joint: name,
                        found: other.to_string(),
                    },
                ));
            }
        };
        let link_of = |tag: &'static str| -> Result<String, UrdfError> {
            let n = self.required(node, tag, &owner)?;
            n.attribute("link").map(str::to_string).ok_or_else(|| {
                self.err(
                    n,
                    UrdfErrorKind::MissingAttribute {
                        element: format!("{owner} {tag}"),
                        attribute: "link",
                    },
                )
            })
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let origin = self.origin(node, &owner)?;
        let moves = matches!(
            kind,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        );
        let axis = match self.child(node, "axis") {
            // A fixed or floating joint's axis means nothing (files write "0 0 0" there).
            Some(_) if !moves => Vector3::x_axis(),
            None => Vector3::x_axis(),
            Some(a) => {
                let v =
                    Vector3::from(self.numbers::<3>(a, "xyz", &owner, Some([1.0, 0.0, 0.0]))?);
                Unit::try_new(v, 1e-12)
                    .ok_or_else(|| self.invalid(a, &owner, "axis has zero length".to_string()))?
            }
        };
        let limit = match self.child(node, "limit") {
            None => None,
            Some(l) => {
                let lim = Limit {
                    lower: self.number(l, "lower", &owner, Some(0.0))?,
                    upper: self.number(l, "upper", &owner, Some(0.0))?,
                    effort: self.number(l, "effort", &owner, Some(0.0))?,
                    velocity: self.number(l, "velocity", &owner, Some(0.0))?,
                };
                if matches!(kind, JointType::Revolute | JointType::Prismatic)
                    && lim.lower > lim.upper
                {
                    return Err(self.invalid(
                        l,
                        &owner,
                        format!("lower {} > upper {}", lim.lower, lim.upper),
                    ));
                }
                Some(lim)
            }
        };
        if matches!(kind, JointType::Revolute | JointType::Prismatic) && limit.is_none() {
            return Err(self.err(
                node,
                UrdfErrorKind::MissingElement {
                    parent: format!("{owner} ({kind_text})"),
                    element: "limit",
                },
            ));
        }
        let mimic = match self.child(node, "mimic") {
            None => None,
            Some(m) => Some(Mimic {
                joint: m.attribute("joint").unwrap_or("").to_string(),
                multiplier: self.number(m, "multiplier", &owner, Some(1.0))?,
                offset: self.number(m, "offset", &owner, Some(0.0))?,
            }),
        };
        Ok(Joint {
            line: self.pos(node).0,
            name,
            kind,
            parent,
            child,
            origin,
            axis,
            limit,
            mimic,
        })
    }
}
