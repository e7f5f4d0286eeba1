//! A protobuf reader written for the tests, independent of the crate's encoder: it parses the
//! wire format, the `google.protobuf.FileDescriptorSet` in a channel's schema (field numbers of
//! `google/protobuf/descriptor.proto`), and decodes a message by that descriptor alone into a
//! JSON value, strictly: every field the descriptor declares at most once, with the wire type
//! its type needs, and nothing else; an absent scalar takes its proto3 default (0, false), an
//! absent message field is an error. Doubles map to JSON numbers (the same f64), non-finite
//! ones to the strings "NaN", "Infinity", "-Infinity" (protobuf's JSON mapping).

#![allow(dead_code)]

use std::collections::BTreeMap;

use serde_json::Value;

/// One wire value.
#[derive(Debug, Clone, Copy)]
pub enum Wire<'a> {
    Varint(u64),
    I64(u64),
    Len(&'a [u8]),
    I32(u32),
}

fn varint(bytes: &[u8], at: &mut usize) -> Result<u64, String> {
    let mut v = 0u64;
    for shift in (0..70).step_by(7) {
        let b = *bytes.get(*at).ok_or("varint runs past the end")?;
        *at += 1;
        if shift == 63 && b > 1 {
            return Err("varint overflows 64 bits".into());
        }
        v |= u64::from(b & 0x7f) << shift;
        if b & 0x80 == 0 {
            return Ok(v);
        }
    }
    Err("varint longer than 10 bytes".into())
}

fn take<'a>(bytes: &'a [u8], at: &mut usize, n: usize) -> Result<&'a [u8], String> {
    let end = at.checked_add(n).filter(|&e| e <= bytes.len());
    let end = end.ok_or_else(|| format!("{n} bytes at {at} run past the end ({})", bytes.len()))?;
    let s = &bytes[*at..end];
    *at = end;
    Ok(s)
}

/// The (field number, value) records of one message, in order.
pub fn records(bytes: &[u8]) -> Result<Vec<(u32, Wire<'_>)>, String> {
    let mut at = 0;
    let mut out = Vec::new();
    while at < bytes.len() {
        let key = varint(bytes, &mut at)?;
        let field = u32::try_from(key >> 3).map_err(|_| "field number too large")?;
        if field == 0 {
            return Err("field number 0".into());
        }
        let value = match key & 7 {
            0 => Wire::Varint(varint(bytes, &mut at)?),
            1 => Wire::I64(u64::from_le_bytes(
                take(bytes, &mut at, 8)?.try_into().unwrap(),
            )),
            2 => {
                let n = varint(bytes, &mut at)? as usize;
                Wire::Len(take(bytes, &mut at, n)?)
            }
            5 => Wire::I32(u32::from_le_bytes(
                take(bytes, &mut at, 4)?.try_into().unwrap(),
            )),
            w => return Err(format!("field {field}: wire type {w} not in proto3")),
        };
        out.push((field, value));
    }
    Ok(out)
}

fn string(w: Wire<'_>) -> Result<String, String> {
    match w {
        Wire::Len(b) => String::from_utf8(b.to_vec()).map_err(|e| e.to_string()),
        other => Err(format!("expected a string, got {other:?}")),
    }
}

fn uint(w: Wire<'_>) -> Result<u64, String> {
    match w {
        Wire::Varint(v) => Ok(v),
        other => Err(format!("expected a varint, got {other:?}")),
    }
}

/// A field of a message descriptor.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldDesc {
    pub name: String,
    pub number: u32,
    /// `FieldDescriptorProto.Label`: 1 optional, 2 required, 3 repeated.
    pub label: u64,
    /// `FieldDescriptorProto.Type`: 1 double, 4 uint64, 8 bool, 11 message, ….
    pub ty: u64,
    /// Fully qualified message type with the leading dot, for type 11.
    pub type_name: Option<String>,
}

/// The messages of a descriptor set by fully qualified name (no leading dot), and per file
/// (name, package, syntax).
#[derive(Debug, Default)]
pub struct Descriptors {
    pub messages: BTreeMap<String, Vec<FieldDesc>>,
    pub files: Vec<(String, String, String)>,
}

/// Parses a serialized `FileDescriptorSet`.
pub fn parse_descriptor_set(bytes: &[u8]) -> Result<Descriptors, String> {
    let mut d = Descriptors::default();
    for (n, w) in records(bytes)? {
        let Wire::Len(file) = w else {
            return Err(format!("FileDescriptorSet field {n}: {w:?}"));
        };
        if n != 1 {
            return Err(format!("FileDescriptorSet has field {n}"));
        }
        let (mut name, mut package, mut syntax) = (String::new(), String::new(), String::new());
        let mut messages = Vec::new();
        for (n, w) in records(file)? {
            match n {
                1 => name = string(w)?,
                2 => package = string(w)?,
                4 => match w {
                    Wire::Len(m) => messages.push(m),
                    other => return Err(format!("message_type: {other:?}")),
                },
                12 => syntax = string(w)?,
                3 | 10 | 11 => return Err("the file has dependencies".into()),
                _ => {}
            }
        }
        for m in messages {
            let mut msg_name = String::new();
            let mut fields = Vec::new();
            for (n, w) in records(m)? {
                match (n, w) {
                    (1, w) => msg_name = string(w)?,
                    (2, Wire::Len(f)) => {
                        let mut fd = FieldDesc {
                            name: String::new(),
                            number: 0,
                            label: 0,
                            ty: 0,
                            type_name: None,
                        };
                        for (n, w) in records(f)? {
                            match n {
                                1 => fd.name = string(w)?,
                                3 => fd.number = uint(w)? as u32,
                                4 => fd.label = uint(w)?,
                                5 => fd.ty = uint(w)?,
                                6 => fd.type_name = Some(string(w)?),
                                _ => {}
                            }
                        }
                        fields.push(fd);
                    }
                    (3, _) | (4, _) => return Err(format!("{msg_name}: nested types")),
                    _ => {}
                }
            }
            let full = if package.is_empty() {
                msg_name
            } else {
                format!("{package}.{msg_name}")
            };
            d.messages.insert(full, fields);
        }
        d.files.push((name, package, syntax));
    }
    Ok(d)
}

fn double(bits: u64) -> Value {
    let v = f64::from_bits(bits);
    if v.is_nan() {
        Value::from("NaN")
    } else if v == f64::INFINITY {
        Value::from("Infinity")
    } else if v == f64::NEG_INFINITY {
        Value::from("-Infinity")
    } else {
        Value::from(v)
    }
}

/// Decodes `bytes` as message `name` (fully qualified, no leading dot) of `d`, strictly (see
/// the module docs). Field names become the JSON keys.
pub fn decode(d: &Descriptors, name: &str, bytes: &[u8]) -> Result<Value, String> {
    let fields = d
        .messages
        .get(name)
        .ok_or_else(|| format!("no message {name} in the descriptor set"))?;
    let mut out = serde_json::Map::new();
    for (n, w) in records(bytes)? {
        let f = fields
            .iter()
            .find(|f| f.number == n)
            .ok_or_else(|| format!("{name}: unknown field {n}"))?;
        if f.label != 1 {
            return Err(format!(
                "{name}.{}: label {} (only singular fields)",
                f.name, f.label
            ));
        }
        let value = match (f.ty, w) {
            (1, Wire::I64(bits)) => double(bits),
            (4, Wire::Varint(v)) => Value::from(v),
            (8, Wire::Varint(v)) if v <= 1 => Value::from(v == 1),
            (11, Wire::Len(b)) => {
                let t = f.type_name.as_deref().unwrap_or("");
                let t = t
                    .strip_prefix('.')
                    .ok_or_else(|| format!("{name}.{}: type name {t} not absolute", f.name))?;
                decode(d, t, b).map_err(|e| format!("{name}.{}: {e}", f.name))?
            }
            (ty, w) => {
                return Err(format!(
                    "{name}.{}: type {ty} with wire value {w:?}",
                    f.name
                ));
            }
        };
        if out.insert(f.name.clone(), value).is_some() {
            return Err(format!("{name}.{}: written twice", f.name));
        }
    }
    for f in fields {
        if !out.contains_key(&f.name) {
            // proto3: an absent scalar holds its default; a message field must be there.
            let default = match f.ty {
                1 => Value::from(0.0),
                4 => Value::from(0u64),
                8 => Value::from(false),
                _ => return Err(format!("{name}.{}: missing", f.name)),
            };
            out.insert(f.name.clone(), default);
        }
    }
    Ok(Value::Object(out))
}
