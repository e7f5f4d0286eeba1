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

/// The numbers 000 to 999 as three digits each, concatenated.
const THREE_DIGITS: &str = {
    const BYTES: [u8; 3000] = {
        let mut b = [0u8; 3000];
        let mut k = 0;
        while k < 1000 {
            b[3 * k] = b'0' + (k / 100) as u8;
            b[3 * k + 1] = b'0' + (k / 10 % 10) as u8;
            b[3 * k + 2] = b'0' + (k % 10) as u8;
            k += 1;
        }
        b
    };
    match std::str::from_utf8(&BYTES) {
        Ok(s) => s,
        Err(_) => panic!("ASCII digits"),
    }
};

/// The digits of `k` < 1000, three of them (leading zeros kept).
fn three(k: u64) -> &'static str {
    let k = k as usize * 3;
    &THREE_DIGITS[k..k + 3]
}

/// Appends `v` rounded to 10⁻⁶ in plain decimal, trailing zeros dropped (`0.0125`, `-1`,
/// `0`): 1 µm, 1 µrad, enough to draw, half as long as an f64 and formatted with integer
/// arithmetic and a table of three-digit groups. |v| ≥ 10¹² or non-finite falls back to
/// [`num`].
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
    if n == 0 {
        // Most components of the link frames: a rotation about one axis, no translation.
        out.push('0');
        return;
    }
    if n < 0 {
        out.push('-');
    }
    let u = n.unsigned_abs();
    let (int, frac) = (u / 1_000_000, u % 1_000_000);
    // The integer part (< 10¹²): its leading group without leading zeros, then whole groups.
    let mut groups = [0u64; 4];
    let (mut rest, mut count) = (int, 0);
    loop {
        groups[count] = rest % 1000;
        count += 1;
        rest /= 1000;
        if rest == 0 {
            break;
        }
    }
    let lead = three(groups[count - 1]);
    let skip = if groups[count - 1] >= 100 {
        0
    } else if groups[count - 1] >= 10 {
        1
    } else {
        2
    };
    out.push_str(&lead[skip..]);
    for g in groups[..count - 1].iter().rev() {
        out.push_str(three(*g));
    }
    if frac != 0 {
        out.push('.');
        out.push_str(three(frac / 1000));
        out.push_str(three(frac % 1000));
        while out.ends_with('0') {
            out.pop();
        }
    }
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

#[cfg(test)]
mod tests {
    use super::fixed;

    /// The same rounding written the plain way: the digits of round(|v| · 10⁶) one by one.
    fn reference(v: f64) -> String {
        let x = v * 1e6;
        let n = if x >= 0.0 {
            (x + 0.5) as i64
        } else {
            (x - 0.5) as i64
        };
        let u = n.unsigned_abs();
        let mut s = format!("{}{}", if n < 0 { "-" } else { "" }, u / 1_000_000);
        if u % 1_000_000 != 0 {
            s += format!(".{:06}", u % 1_000_000).trim_end_matches('0');
        }
        s
    }

    fn text(v: f64) -> String {
        let mut out = String::new();
        fixed(&mut out, v);
        out
    }

    #[test]
    fn fixed_is_the_rounded_decimal() {
        for (v, want) in [
            (0.0, "0"),
            (-0.0, "0"),
            (1.0, "1"),
            (-1.0, "-1"),
            (0.0125, "0.0125"),
            (-0.0000004, "0"),
            (-0.0000006, "-0.000001"),
            (123.456789, "123.456789"),
            (1000.5, "1000.5"),
            (123_456_789.0, "123456789"),
            (-7_000_005.0, "-7000005"),
            (1e-7, "0"),
            (0.9999996, "1"),
        ] {
            assert_eq!(text(v), want, "{v}");
        }
        // Pseudo-random values over many magnitudes (a 64-bit LCG), against the reference and,
        // where v · 10⁶ is exact to well below 0.5 (|v| < 10⁹) and away from ties, against the
        // standard library's `{:.6}`.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let v = mantissa * 10f64.powi((state % 15) as i32 - 3);
            assert_eq!(text(v), reference(v), "{v:e}");
            let scaled = (v * 1e6).abs();
            if v.abs() < 1e9 && (scaled - scaled.floor() - 0.5).abs() > 1e-3 {
                let std = format!("{v:.6}");
                let std = std.trim_end_matches('0').trim_end_matches('.');
                let std = if std == "-0" { "0" } else { std };
                assert_eq!(text(v), std, "{v:e}");
            }
        }
        assert_eq!(text(f64::NAN), "null");
        assert_eq!(text(2e12), "2000000000000.0"); // beyond 10¹²: ryu, as any JSON number
    }
}
