//! Hand-written JSON into a reused `String`: the per-sample path allocates nothing once its
//! buffers have grown, and numbers go through `ryu` (shortest round-trip form, so an f64 read
//! back is the f64 written). Non-finite numbers, which JSON cannot hold, are written as `null`.

use nalgebra::{UnitQuaternion, Vector3};

/// Appends an f64 in its shortest round-trip form (`null` if not finite).
pub(crate) fn num(out: &mut String, v: f64) {
    if v.is_finite() {
        out.push_str(ryu::Buffer::new().format_finite(v));
    } else {
        out.push_str("null");
    }
}

/// Appends `v` rounded to 10⁻⁶ in plain decimal, trailing zeros dropped (`0.0125`, `-1`,
/// `0`): 1 µm, 1 µrad, enough to draw, half as long as an f64 and formatted with integer
/// arithmetic only. |v| ≥ 10¹² or non-finite falls back to [`num`].
pub(crate) fn fixed(out: &mut String, v: f64) {
    if !v.is_finite() || v.abs() >= 1e12 {
        return num(out, v);
    }
    let x = v * 1e6;
    let n = if x >= 0.0 {
        (x + 0.5) as i64
    } else {
        (x - 0.5) as i64
    };
    let mut buf = [0u8; 24];
    let mut i = buf.len();
    let u = n.unsigned_abs();
    let (mut int, mut frac) = (u / 1_000_000, u % 1_000_000);
    if frac != 0 {
        let mut digits = 6;
        while frac % 10 == 0 {
            frac /= 10;
            digits -= 1;
        }
        for _ in 0..digits {
            i -= 1;
            buf[i] = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        i -= 1;
        buf[i] = b'.';
    }
    loop {
        i -= 1;
        buf[i] = b'0' + (int % 10) as u8;
        int /= 10;
        if int == 0 {
            break;
        }
    }
    if n < 0 {
        i -= 1;
        buf[i] = b'-';
    }
    out.push_str(std::str::from_utf8(&buf[i..]).expect("ASCII digits"));
}

/// Appends an unsigned integer.
pub(crate) fn int(out: &mut String, v: u64) {
    use std::fmt::Write as _;
    let _ = write!(out, "{v}");
}

/// Appends a boolean.
pub(crate) fn boolean(out: &mut String, v: bool) {
    out.push_str(if v { "true" } else { "false" });
}

/// Appends `"s"`; `s` must need no escaping (our names and ids do not).
pub(crate) fn string(out: &mut String, s: &str) {
    debug_assert!(!s.contains(['"', '\\']) && !s.chars().any(char::is_control));
    out.push('"');
    out.push_str(s);
    out.push('"');
}

/// Appends `{"x":…,"y":…,"z":…}` with f64 precision.
pub(crate) fn vec3(out: &mut String, v: &Vector3<f64>) {
    out.push_str("{\"x\":");
    num(out, v.x);
    out.push_str(",\"y\":");
    num(out, v.y);
    out.push_str(",\"z\":");
    num(out, v.z);
    out.push('}');
}

/// Appends `{"x":…,"y":…,"z":…}` to 10⁻⁶ (drawing only, [`fixed`]).
pub(crate) fn vec3_fixed(out: &mut String, v: &Vector3<f64>) {
    out.push_str("{\"x\":");
    fixed(out, v.x);
    out.push_str(",\"y\":");
    fixed(out, v.y);
    out.push_str(",\"z\":");
    fixed(out, v.z);
    out.push('}');
}

/// Appends a quaternion `{"x":…,"y":…,"z":…,"w":…}`: f64 if `exact`, else to 10⁻⁶.
pub(crate) fn quat(out: &mut String, q: &UnitQuaternion<f64>, exact: bool) {
    let c = &q.quaternion().coords; // (i, j, k, w)
    let n = if exact { num } else { fixed };
    out.push_str("{\"x\":");
    n(out, c[0]);
    out.push_str(",\"y\":");
    n(out, c[1]);
    out.push_str(",\"z\":");
    n(out, c[2]);
    out.push_str(",\"w\":");
    n(out, c[3]);
    out.push('}');
}

/// Appends a Foxglove `time` (or `duration`) `{"sec":…,"nsec":…}` of `ns` nanoseconds.
pub(crate) fn time(out: &mut String, ns: u64) {
    out.push_str("{\"sec\":");
    int(out, ns / 1_000_000_000);
    out.push_str(",\"nsec\":");
    int(out, ns % 1_000_000_000);
    out.push('}');
}

/// The identity orientation as a Foxglove `Quaternion`.
pub(crate) const IDENTITY: &str = "{\"x\":0,\"y\":0,\"z\":0,\"w\":1}";

/// Appends a Foxglove `Pose` `{"position":…,"orientation":…}` to 10⁻⁶.
pub(crate) fn pose(out: &mut String, p: &Vector3<f64>, q: &UnitQuaternion<f64>) {
    out.push_str("{\"position\":");
    vec3_fixed(out, p);
    out.push_str(",\"orientation\":");
    quat(out, q, false);
    out.push('}');
}

/// Appends a Foxglove `Pose` at `p` with the identity orientation.
pub(crate) fn position(out: &mut String, p: &Vector3<f64>) {
    out.push_str("{\"position\":");
    vec3_fixed(out, p);
    out.push_str(",\"orientation\":");
    out.push_str(IDENTITY);
    out.push('}');
}

/// A Foxglove `Color` `{"r":…,"g":…,"b":…,"a":…}` (channels in [0, 1]) as JSON text: the
/// colours are constants, so they are written once, by hand.
pub(crate) type Color = &'static str;

/// Time t (s) as MCAP log time: round(t · 10⁹) ns; negative or non-finite t gives 0.
pub(crate) fn nanos(t: f64) -> u64 {
    let ns = (t * 1e9).round();
    if ns.is_finite() && ns > 0.0 {
        ns as u64
    } else {
        0
    }
}
