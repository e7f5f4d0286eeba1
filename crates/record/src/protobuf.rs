//! The Protocol Buffers wire format, as far as the signal messages and their descriptors need
//! it (protobuf.dev, "Encoding"): a record is a key varint (field number << 3 | wire type)
//! followed by the value — a varint (wire type 0: integers, booleans), 8 little-endian bytes
//! (wire type 1: `double`, so an f64 is stored bit for bit, NaN and ±∞ included), or a length
//! varint and that many bytes (wire type 2: strings, bytes, nested messages).
//!
//! Everything appends to a reused `Vec<u8>`: once it has grown, encoding allocates nothing.
//! These functions write every field they are given, in the order given (field-number order);
//! the signal messages leave out scalars at their proto3 default themselves
//! (`crate::signals`), the descriptors (proto2, where presence matters) do not.

/// Wire type of varints.
const VARINT: u64 = 0;
/// Wire type of 64-bit fixed-size values.
const I64: u64 = 1;
/// Wire type of length-delimited values.
const LEN: u64 = 2;

/// Appends `v` as a base-128 varint, least significant group first.
pub(crate) fn varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8 & 0x7f) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

fn key(out: &mut Vec<u8>, field: u32, wire: u64) {
    varint(out, (u64::from(field) << 3) | wire);
}

/// A `double` field.
pub(crate) fn double(out: &mut Vec<u8>, field: u32, v: f64) {
    if field < 16 {
        // A one-byte key: key and value in one 9-byte append.
        let b = v.to_le_bytes();
        let k = ((u64::from(field) << 3) | I64) as u8;
        out.extend_from_slice(&[k, b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]);
    } else {
        key(out, field, I64);
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// A `uint64`, `uint32`, `int32` (non-negative) or enum field.
pub(crate) fn uint(out: &mut Vec<u8>, field: u32, v: u64) {
    key(out, field, VARINT);
    varint(out, v);
}

/// A `bool` field.
pub(crate) fn boolean(out: &mut Vec<u8>, field: u32, v: bool) {
    uint(out, field, u64::from(v));
}

/// A `string` or `bytes` field.
pub(crate) fn bytes(out: &mut Vec<u8>, field: u32, data: &[u8]) {
    key(out, field, LEN);
    varint(out, data.len() as u64);
    out.extend_from_slice(data);
}

/// Starts a nested message in `field` whose length, `len` bytes, is known up front (its fields
/// then follow; no [`end`]).
pub(crate) fn sized(out: &mut Vec<u8>, field: u32, len: usize) {
    key(out, field, LEN);
    varint(out, len as u64);
}

/// Starts a nested message in `field`; returns the mark [`end`] needs. The length is not known
/// yet, so one byte is reserved for it.
#[must_use]
pub(crate) fn begin(out: &mut Vec<u8>, field: u32) -> usize {
    key(out, field, LEN);
    out.push(0);
    out.len()
}

/// Ends the nested message started at `mark`: writes its length, moving the message up when
/// the length needs more than the one reserved byte (≥ 128 bytes).
pub(crate) fn end(out: &mut Vec<u8>, mark: usize) {
    let len = out.len() - mark;
    if len < 0x80 {
        out[mark - 1] = len as u8;
        return;
    }
    let mut prefix = [0u8; 10];
    let mut n = 0;
    let mut v = len as u64;
    while v >= 0x80 {
        prefix[n] = (v as u8 & 0x7f) | 0x80;
        v >>= 7;
        n += 1;
    }
    prefix[n] = v as u8;
    n += 1;
    let extra = n - 1;
    let old = out.len();
    out.resize(old + extra, 0);
    out.copy_within(mark..old, mark + extra);
    out[mark - 1..mark - 1 + n].copy_from_slice(&prefix[..n]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varints_follow_the_wire_format() {
        let mut out = Vec::new();
        varint(&mut out, 1);
        varint(&mut out, 150);
        varint(&mut out, u64::MAX);
        assert_eq!(
            out,
            [
                0x01, 0x96, 0x01, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01
            ]
        );
    }

    #[test]
    fn a_long_nested_message_gets_a_two_byte_length() {
        let mut out = vec![0xaa];
        let mark = begin(&mut out, 2);
        for k in 0..20 {
            double(&mut out, 1, f64::from(k));
        }
        end(&mut out, mark);
        // key 0x12 (field 2, LEN), then 180 = 0xb4 0x01, then 20 × 9 bytes.
        assert_eq!(&out[..4], &[0xaa, 0x12, 0xb4, 0x01]);
        assert_eq!(out.len(), 4 + 180);
        assert_eq!(out[4], 0x09);
        assert_eq!(&out[5..13], &0f64.to_le_bytes());
        assert_eq!(&out[out.len() - 8..], &19f64.to_le_bytes());
    }
}
