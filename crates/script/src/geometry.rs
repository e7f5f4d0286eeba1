//! Script types for geometry: `Vec3` (m), `Angle` (stored in rad, typed with `deg`/`rad`) and
//! `Orientation` (a contact frame R_c whose z axis is the surface normal).

use nalgebra::{Matrix3, Rotation3, Vector3};
use rhai::{Dynamic, Engine, EvalAltResult, FLOAT, INT, Position};

/// A 3-vector in world coordinates (m for positions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vec3(pub Vector3<f64>);

/// An angle; scripts create it with `deg(x)` or `rad(x)`, so the unit is always written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angle {
    /// The angle (rad).
    pub rad: f64,
}

/// A contact frame R_c: its columns are the frame's x, y, z axes in world coordinates; z is the
/// surface normal pointing out of the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation(pub Matrix3<f64>);

/// A runtime error raised by an API function; rhai fills in the call position.
pub(crate) fn rt(message: impl Into<String>) -> Box<EvalAltResult> {
    EvalAltResult::ErrorRuntime(message.into().into(), Position::NONE).into()
}

/// A type error raised by an API function (expected, actual type names).
pub(crate) fn type_err(expected: &str, actual: &str) -> Box<EvalAltResult> {
    EvalAltResult::ErrorMismatchDataType(expected.into(), actual.into(), Position::NONE).into()
}

/// A number from a script value: a float or an integer.
pub(crate) fn num(value: &Dynamic, what: &str) -> Result<f64, Box<EvalAltResult>> {
    if let Some(x) = value.clone().try_cast::<FLOAT>() {
        Ok(x)
    } else if let Some(i) = value.clone().try_cast::<INT>() {
        Ok(i as f64)
    } else {
        Err(type_err(&format!("a number for {what}"), value.type_name()))
    }
}

/// A finite number, else an error naming `what`.
pub(crate) fn finite(x: f64, what: &str) -> Result<f64, Box<EvalAltResult>> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(rt(format!("{what} must be finite, got {x}")))
    }
}

/// The frame whose z axis is the unit normal `n`: x is world x projected onto the surface
/// (world z when the normal is horizontal along x), y = z × x.
pub fn frame_from_normal(n: &Vector3<f64>) -> Option<Matrix3<f64>> {
    let norm = n.norm();
    if !(norm.is_finite() && norm > 1e-9) {
        return None;
    }
    let z = n / norm;
    let project = |a: Vector3<f64>| a - z * z.dot(&a);
    let mut x = project(Vector3::x());
    if x.norm() < 1e-6 {
        x = project(Vector3::z());
    }
    let x = x.normalize();
    let y = z.cross(&x);
    Some(Matrix3::from_columns(&[x, y, z]))
}

/// Reflection through the sagittal plane y = 0 (left ↔ right), S = diag(1, −1, 1).
fn mirror_matrix() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0))
}

fn fmt_vec(v: &Vector3<f64>) -> String {
    format!("vec3({}, {}, {})", v.x, v.y, v.z)
}

/// Registers `Vec3`, `Angle`, `Orientation` and their functions.
pub(crate) fn register(engine: &mut Engine) {
    engine.register_type_with_name::<Vec3>("Vec3");
    engine.register_type_with_name::<Angle>("Angle");
    engine.register_type_with_name::<Orientation>("Orientation");

    // Vec3
    engine.register_fn(
        "vec3",
        |x: Dynamic, y: Dynamic, z: Dynamic| -> Result<Vec3, Box<EvalAltResult>> {
            Ok(Vec3(Vector3::new(
                finite(num(&x, "x")?, "x")?,
                finite(num(&y, "y")?, "y")?,
                finite(num(&z, "z")?, "z")?,
            )))
        },
    );
    engine.register_get("x", |v: &mut Vec3| v.0.x);
    engine.register_get("y", |v: &mut Vec3| v.0.y);
    engine.register_get("z", |v: &mut Vec3| v.0.z);
    engine.register_set(
        "x",
        |v: &mut Vec3, x: Dynamic| -> Result<(), Box<EvalAltResult>> {
            v.0.x = finite(num(&x, "x")?, "x")?;
            Ok(())
        },
    );
    engine.register_set(
        "y",
        |v: &mut Vec3, y: Dynamic| -> Result<(), Box<EvalAltResult>> {
            v.0.y = finite(num(&y, "y")?, "y")?;
            Ok(())
        },
    );
    engine.register_set(
        "z",
        |v: &mut Vec3, z: Dynamic| -> Result<(), Box<EvalAltResult>> {
            v.0.z = finite(num(&z, "z")?, "z")?;
            Ok(())
        },
    );
    engine.register_fn("+", |a: Vec3, b: Vec3| Vec3(a.0 + b.0));
    engine.register_fn("-", |a: Vec3, b: Vec3| Vec3(a.0 - b.0));
    engine.register_fn("-", |a: Vec3| Vec3(-a.0));
    engine.register_fn("*", |a: Vec3, k: FLOAT| Vec3(a.0 * k));
    engine.register_fn("*", |k: FLOAT, a: Vec3| Vec3(a.0 * k));
    engine.register_fn("*", |a: Vec3, k: INT| Vec3(a.0 * k as f64));
    engine.register_fn("*", |k: INT, a: Vec3| Vec3(a.0 * k as f64));
    engine.register_fn(
        "/",
        |a: Vec3, k: Dynamic| -> Result<Vec3, Box<EvalAltResult>> {
            let k = num(&k, "the divisor")?;
            if k == 0.0 {
                return Err(rt("division of a Vec3 by zero"));
            }
            Ok(Vec3(a.0 / k))
        },
    );
    engine.register_fn("==", |a: Vec3, b: Vec3| a == b);
    engine.register_fn("!=", |a: Vec3, b: Vec3| a != b);
    engine.register_fn("dot", |a: Vec3, b: Vec3| a.0.dot(&b.0));
    engine.register_fn("cross", |a: Vec3, b: Vec3| Vec3(a.0.cross(&b.0)));
    engine.register_fn("norm", |a: Vec3| a.0.norm());
    engine.register_fn(
        "normalized",
        |a: Vec3| -> Result<Vec3, Box<EvalAltResult>> {
            let n = a.0.norm();
            if n < 1e-12 {
                return Err(rt("cannot normalise the zero vector"));
            }
            Ok(Vec3(a.0 / n))
        },
    );
    engine.register_fn("mirror", |a: Vec3| Vec3(Vector3::new(a.0.x, -a.0.y, a.0.z)));
    engine.register_fn("to_string", |a: &mut Vec3| fmt_vec(&a.0));
    engine.register_fn("to_debug", |a: &mut Vec3| fmt_vec(&a.0));

    // Angle
    engine.register_fn("deg", |x: Dynamic| -> Result<Angle, Box<EvalAltResult>> {
        Ok(Angle {
            rad: finite(num(&x, "an angle in degrees")?, "an angle")?.to_radians(),
        })
    });
    engine.register_fn("rad", |x: Dynamic| -> Result<Angle, Box<EvalAltResult>> {
        Ok(Angle {
            rad: finite(num(&x, "an angle in radians")?, "an angle")?,
        })
    });
    engine.register_get("deg", |a: &mut Angle| a.rad.to_degrees());
    engine.register_get("rad", |a: &mut Angle| a.rad);
    engine.register_fn("+", |a: Angle, b: Angle| Angle { rad: a.rad + b.rad });
    engine.register_fn("-", |a: Angle, b: Angle| Angle { rad: a.rad - b.rad });
    engine.register_fn("-", |a: Angle| Angle { rad: -a.rad });
    engine.register_fn("*", |a: Angle, k: FLOAT| Angle { rad: a.rad * k });
    engine.register_fn("*", |k: FLOAT, a: Angle| Angle { rad: a.rad * k });
    engine.register_fn("*", |a: Angle, k: INT| Angle {
        rad: a.rad * k as f64,
    });
    engine.register_fn("to_string", |a: &mut Angle| {
        format!("deg({})", a.rad.to_degrees())
    });
    engine.register_fn("to_debug", |a: &mut Angle| {
        format!("deg({})", a.rad.to_degrees())
    });

    // Orientation
    engine.register_fn("flat", || Orientation(Matrix3::identity()));
    engine.register_fn("rpy", |roll: Angle, pitch: Angle, yaw: Angle| {
        Orientation(Rotation3::from_euler_angles(roll.rad, pitch.rad, yaw.rad).into_inner())
    });
    engine.register_fn(
        "normal",
        |n: Vec3| -> Result<Orientation, Box<EvalAltResult>> {
            frame_from_normal(&n.0).map(Orientation).ok_or_else(|| {
                rt(format!(
                    "a surface normal must be non-zero, got {}",
                    fmt_vec(&n.0)
                ))
            })
        },
    );
    engine.register_fn("mirror", |o: Orientation| {
        let s = mirror_matrix();
        Orientation(s * o.0 * s)
    });
    engine.register_get("normal", |o: &mut Orientation| {
        Vec3(o.0.column(2).into_owned())
    });
    engine.register_get("x_axis", |o: &mut Orientation| {
        Vec3(o.0.column(0).into_owned())
    });
    engine.register_get("y_axis", |o: &mut Orientation| {
        Vec3(o.0.column(1).into_owned())
    });
    engine.register_fn("*", |o: Orientation, v: Vec3| Vec3(o.0 * v.0));
    engine.register_fn("to_string", |o: &mut Orientation| {
        format!(
            "orientation(normal {})",
            fmt_vec(&o.0.column(2).into_owned())
        )
    });
    engine.register_fn("to_debug", |o: &mut Orientation| {
        format!(
            "orientation(normal {})",
            fmt_vec(&o.0.column(2).into_owned())
        )
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_normal_matches_rpy_pitch_minus_90() {
        let r = frame_from_normal(&Vector3::new(-1.0, 0.0, 0.0)).unwrap();
        let expect = Rotation3::from_euler_angles(0.0, (-90f64).to_radians(), 0.0).into_inner();
        assert!((r - expect).abs().max() < 1e-12, "{r} vs {expect}");
    }

    #[test]
    fn normal_frame_is_a_rotation() {
        let r = frame_from_normal(&Vector3::new(0.3, -0.2, 0.9)).unwrap();
        assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        assert!((r.column(2) - Vector3::new(0.3, -0.2, 0.9).normalize()).norm() < 1e-12);
        assert!(frame_from_normal(&Vector3::zeros()).is_none());
    }
}
