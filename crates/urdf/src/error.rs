//! Errors reading a URDF: the file, the line and column (1-based) of the element at fault, and
//! what is wrong with which element or attribute.

use std::path::PathBuf;

/// A URDF could not be used. Nothing is built from a file that gives one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct UrdfError {
    /// The file at fault.
    pub file: PathBuf,
    /// Line (1-based) of the element at fault, where known.
    pub line: Option<u32>,
    /// Column (1-based), where known.
    pub column: Option<u32>,
    /// What went wrong.
    pub kind: UrdfErrorKind,
}

/// What went wrong in a URDF.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfErrorKind {
    /// The file could not be read.
    Io {
        /// The operating system's message.
        message: String,
    },
    /// Larger than [`crate::MAX_URDF_BYTES`].
    TooLarge {
        /// The limit (bytes).
        limit_bytes: u64,
    },
    /// Not well-formed XML.
    Xml {
        /// The parser's message.
        message: String,
    },
    /// The root element is not `<robot>`.
    NotARobot {
        /// The root element's name.
        found: String,
    },
    /// A required child element is missing.
    MissingElement {
        /// The element that lacks it, e.g. `joint "knee"`.
        parent: String,
        /// The missing child's name.
        element: &'static str,
    },
    /// A required attribute is missing.
    MissingAttribute {
        /// The element that lacks it.
        element: String,
        /// The attribute's name.
        attribute: &'static str,
    },
    /// An attribute does not hold the numbers it must.
    BadNumber {
        /// The element, e.g. `link "pelvis" inertia`.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// Its text.
        value: String,
        /// How many numbers it must hold.
        expected: usize,
    },
    /// A value is well-formed but not acceptable (a negative mass, an inertia that no body
    /// has, a zero axis, lower > upper).
    Invalid {
        /// The element.
        element: String,
        /// Why.
        message: String,
    },
    /// A joint type this reader does not know.
    UnknownJointType {
        /// The joint.
        joint: String,
        /// Its `type`.
        found: String,
    },
    /// Two links or two joints share a name.
    Duplicate {
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a link the file does not define.
    UnknownLink {
        /// The joint.
        joint: String,
        /// The link it names.
        link: String,
    },
    /// The links do not form a tree (a link with two parent joints, or a cycle).
    NotATree {
        /// The link at fault.
        link: String,
        /// Why.
        message: String,
    },
    /// The chosen floating base cannot be one.
    BadBase {
        /// The base link asked for.
        link: String,
        /// Why.
        message: String,
    },
    /// A joint to lock is not a movable joint of the tree below the base.
    BadLock {
        /// The joint.
        joint: String,
        /// Why.
        message: String,
    },
}

impl UrdfError {
    pub(crate) fn at(file: &std::path::Path, pos: Option<(u32, u32)>, kind: UrdfErrorKind) -> Self {
        UrdfError {
            file: file.to_path_buf(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            kind,
        }
    }

    fn render(&self) -> String {
        let place = match (self.line, self.column) {
            (Some(l), Some(c)) => format!("{}:{l}:{c}", self.file.display()),
            (Some(l), None) => format!("{}:{l}", self.file.display()),
            _ => format!("{}", self.file.display()),
        };
        let what = match &self.kind {
            UrdfErrorKind::Io { message } => format!("cannot read: {message}"),
            UrdfErrorKind::TooLarge { limit_bytes } => {
                format!(
                    "larger than {} MiB, the limit for URDF files",
                    limit_bytes >> 20
                )
            }
            UrdfErrorKind::Xml { message } => format!("not well-formed XML: {message}"),
            UrdfErrorKind::NotARobot { found } => {
                format!("the root element is <{found}>, a URDF's is <robot>")
            }
            UrdfErrorKind::MissingElement { parent, element } => {
                format!("{parent}: has no <{element}>")
            }
            UrdfErrorKind::MissingAttribute { element, attribute } => {
                format!("{element}: has no attribute `{attribute}`")
            }
            UrdfErrorKind::BadNumber {
                element,
                attribute,
                value,
                expected,
            } => format!(
                "{element}: `{attribute}` = \"{value}\" is not {expected} finite number{}",
                if *expected == 1 { "" } else { "s" }
            ),
            UrdfErrorKind::Invalid { element, message } => format!("{element}: {message}"),
            UrdfErrorKind::UnknownJointType { joint, found } => format!(
                "joint \"{joint}\": type \"{found}\" is not one of revolute, continuous, prismatic, fixed, floating"
            ),
            UrdfErrorKind::Duplicate { what, name } => {
                format!("a second {what} named \"{name}\"")
            }
            UrdfErrorKind::UnknownLink { joint, link } => {
                format!("joint \"{joint}\": no link named \"{link}\" in the file")
            }
            UrdfErrorKind::NotATree { link, message } => format!("link \"{link}\": {message}"),
            UrdfErrorKind::BadBase { link, message } => {
                format!("base link \"{link}\": {message}")
            }
            UrdfErrorKind::BadLock { joint, message } => {
                format!("joint \"{joint}\" to lock: {message}")
            }
        };
        format!("{place}: {what}")
    }
}
