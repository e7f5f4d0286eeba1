//! The protobuf schema of the signal channels: the messages of `mcdcm/signals.proto` (proto3,
//! package `mcdcm`) and their serialized `google.protobuf.FileDescriptorSet`, which MCAP's
//! `protobuf` schema encoding asks for (the schema name being the fully qualified message name,
//! `mcdcm.Com`). The set is built here by hand from `google/protobuf/descriptor.proto`'s field
//! numbers, so no protobuf compiler or runtime is needed.
//!
//! ```proto
//! syntax = "proto3";
//! package mcdcm;
//! message Vector3 { double x = 1; double y = 2; double z = 3; }            // SI
//! message Quaternion { double x = 1; double y = 2; double z = 3; double w = 4; }
//! message Com { double t = 1; Vector3 com_ref = 2; Vector3 com = 3; Vector3 com_vel = 4; }
//! message Dcm { double t = 1; Vector3 dcm_ref = 2; Vector3 dcm = 3; }
//! message Vrp { double t = 1; Vector3 vrp_ref = 2; Vector3 vrp = 3; }
//! message LimbWrench { Vector3 force = 1; Vector3 torque = 2; Vector3 force_cmd = 3;
//!   Vector3 torque_cmd = 4; double normal_force = 5; bool planned_contact = 6;
//!   bool measured_contact = 7; }
//! message ContactWrenches { double t = 1; LimbWrench foot_r = 2; LimbWrench foot_l = 3;
//!   LimbWrench hand_r = 4; LimbWrench hand_l = 5; }                        // limbs in plant order
//! message JointValues { double alpha = 1; double beta = 2; double d = 3; double gamma1 = 4;
//!   double gamma2 = 5; double gamma3 = 6; }
//! message LimbJoints { JointValues q = 1; JointValues tau = 2; }
//! message Joints { double t = 1; LimbJoints foot_r = 2; … LimbJoints hand_l = 5; }
//! message Stance { double t = 1; uint64 stance = 2; double torso_tilt = 3; double w_div = 4;
//!   Vector3 base_position = 5; Quaternion torso = 6; }
//! message Estimate { double t = 1; Vector3 com_true = 2; Vector3 com_offset = 3;
//!   Vector3 com_shift = 4; Vector3 force = 5; }                            // m, m, m, N
//! ```

use crate::frames::JOINT_NAMES;
use crate::protobuf;

/// The `.proto` file the descriptors describe.
pub const SIGNALS_PROTO: &str = "mcdcm/signals.proto";
/// Its package.
const PACKAGE: &str = "mcdcm";

/// Field number of a limb's entry in `ContactWrenches` and `Joints`: 2, 3, … in plant order
/// (field 1 is `t`).
pub(crate) fn limb_field(l: usize) -> u32 {
    l as u32 + 2
}

/// Field number of joint `k` in `JointValues`.
pub(crate) fn joint_field(k: usize) -> u32 {
    k as u32 + 1
}

/// The type of a field.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Double,
    Uint64,
    Bool,
    /// A message of this package, by its short name.
    Message(&'static str),
}

struct Field {
    name: String,
    number: u32,
    kind: Kind,
}

struct Message {
    name: &'static str,
    fields: Vec<Field>,
}

fn message(name: &'static str, fields: &[(&str, Kind)]) -> Message {
    Message {
        name,
        fields: fields
            .iter()
            .enumerate()
            .map(|(k, (n, kind))| Field {
                name: (*n).to_string(),
                number: k as u32 + 1,
                kind: *kind,
            })
            .collect(),
    }
}

/// A protobuf identifier for a limb name: characters other than ASCII letters, digits and `_`
/// become `_`, and a leading digit gets a `_` before it (TORO's `foot_r` … stay as they are).
pub(crate) fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

fn per_limb(name: &'static str, limbs: &[&str], kind: Kind) -> Message {
    let mut fields = vec![Field {
        name: "t".into(),
        number: 1,
        kind: Kind::Double,
    }];
    for (l, limb) in limbs.iter().enumerate() {
        fields.push(Field {
            name: identifier(limb),
            number: limb_field(l),
            kind,
        });
    }
    Message { name, fields }
}

fn messages(limbs: &[&str]) -> Vec<Message> {
    use Kind::{Bool, Double, Uint64};
    const V: Kind = Kind::Message("Vector3");
    let joints: Vec<(&str, Kind)> = JOINT_NAMES.iter().map(|j| (*j, Double)).collect();
    vec![
        message("Vector3", &[("x", Double), ("y", Double), ("z", Double)]),
        message(
            "Quaternion",
            &[("x", Double), ("y", Double), ("z", Double), ("w", Double)],
        ),
        message(
            "Com",
            &[("t", Double), ("com_ref", V), ("com", V), ("com_vel", V)],
        ),
        message("Dcm", &[("t", Double), ("dcm_ref", V), ("dcm", V)]),
        message("Vrp", &[("t", Double), ("vrp_ref", V), ("vrp", V)]),
        message(
            "LimbWrench",
            &[
                ("force", V),
                ("torque", V),
                ("force_cmd", V),
                ("torque_cmd", V),
                ("normal_force", Double),
                ("planned_contact", Bool),
                ("measured_contact", Bool),
            ],
        ),
        per_limb("ContactWrenches", limbs, Kind::Message("LimbWrench")),
        message("JointValues", &joints),
        message(
            "LimbJoints",
            &[
                ("q", Kind::Message("JointValues")),
                ("tau", Kind::Message("JointValues")),
            ],
        ),
        per_limb("Joints", limbs, Kind::Message("LimbJoints")),
        message(
            "Stance",
            &[
                ("t", Double),
                ("stance", Uint64),
                ("torso_tilt", Double),
                ("w_div", Double),
                ("base_position", V),
                ("torso", Kind::Message("Quaternion")),
            ],
        ),
        message(
            "Estimate",
            &[
                ("t", Double),
                ("com_true", V),
                ("com_offset", V),
                ("com_shift", V),
                ("force", V),
            ],
        ),
    ]
}

// google/protobuf/descriptor.proto field numbers and enum values.
const SET_FILE: u32 = 1;
const FILE_NAME: u32 = 1;
const FILE_PACKAGE: u32 = 2;
const FILE_MESSAGE_TYPE: u32 = 4;
const FILE_SYNTAX: u32 = 12;
const MESSAGE_NAME: u32 = 1;
const MESSAGE_FIELD: u32 = 2;
const FIELD_NAME: u32 = 1;
const FIELD_NUMBER: u32 = 3;
const FIELD_LABEL: u32 = 4;
const FIELD_TYPE: u32 = 5;
const FIELD_TYPE_NAME: u32 = 6;
const LABEL_OPTIONAL: u64 = 1;
const TYPE_DOUBLE: u64 = 1;
const TYPE_UINT64: u64 = 4;
const TYPE_BOOL: u64 = 8;
const TYPE_MESSAGE: u64 = 11;

/// The serialized `FileDescriptorSet` of `mcdcm/signals.proto` for a robot with `limbs` (in
/// plant order): one file, the messages above. The same bytes serve every signal channel; each
/// channel's schema name picks its message.
pub(crate) fn file_descriptor_set(limbs: &[&str]) -> Vec<u8> {
    let mut out = Vec::with_capacity(2048);
    let file = protobuf::begin(&mut out, SET_FILE);
    protobuf::bytes(&mut out, FILE_NAME, SIGNALS_PROTO.as_bytes());
    protobuf::bytes(&mut out, FILE_PACKAGE, PACKAGE.as_bytes());
    for m in messages(limbs) {
        let msg = protobuf::begin(&mut out, FILE_MESSAGE_TYPE);
        protobuf::bytes(&mut out, MESSAGE_NAME, m.name.as_bytes());
        for f in &m.fields {
            let field = protobuf::begin(&mut out, MESSAGE_FIELD);
            protobuf::bytes(&mut out, FIELD_NAME, f.name.as_bytes());
            protobuf::uint(&mut out, FIELD_NUMBER, u64::from(f.number));
            protobuf::uint(&mut out, FIELD_LABEL, LABEL_OPTIONAL);
            let ty = match f.kind {
                Kind::Double => TYPE_DOUBLE,
                Kind::Uint64 => TYPE_UINT64,
                Kind::Bool => TYPE_BOOL,
                Kind::Message(_) => TYPE_MESSAGE,
            };
            protobuf::uint(&mut out, FIELD_TYPE, ty);
            if let Kind::Message(name) = f.kind {
                let full = format!(".{PACKAGE}.{name}");
                protobuf::bytes(&mut out, FIELD_TYPE_NAME, full.as_bytes());
            }
            protobuf::end(&mut out, field);
        }
        protobuf::end(&mut out, msg);
    }
    protobuf::bytes(&mut out, FILE_SYNTAX, b"proto3");
    protobuf::end(&mut out, file);
    out
}

#[cfg(test)]
mod tests {
    use super::identifier;

    #[test]
    fn limb_names_become_identifiers() {
        assert_eq!(identifier("foot_r"), "foot_r");
        assert_eq!(identifier("left hand-2"), "left_hand_2");
        assert_eq!(identifier("2nd"), "_2nd");
        assert_eq!(identifier(""), "_");
    }
}
