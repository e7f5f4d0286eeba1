//! `trajectory.csv`: one row per control tick, every value in SI units, written as Rust's
//! shortest round-trip decimal form (so reading a value back gives the same f64).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use mcdcm_plant::NUM_LIMBS;
use mcdcm_robot::Limb;

use crate::error::SimError;
use crate::sample::Sample;

const JOINT_NAMES: [&str; 6] = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"];

/// The column names of `trajectory.csv`, in order (TORO's joints: `tau_<limb>_<joint>`, then
/// `q_<limb>_<joint>`).
pub fn csv_columns() -> Vec<String> {
    let mut joints = Vec::new();
    for prefix in ["tau", "q"] {
        for limb in Limb::ALL {
            for j in JOINT_NAMES {
                joints.push(format!("{prefix}_{}_{j}", limb.name()));
            }
        }
    }
    columns_with(joints)
}

/// The column names of a URDF robot's `trajectory.csv`: TORO's but for the joint columns,
/// `tau.<joint>` for each of `joints` (the URDF's names, tree order), then `q.<joint>`.
pub fn csv_columns_named(joints: &[String]) -> Vec<String> {
    let mut cols: Vec<String> = joints.iter().map(|j| format!("tau.{j}")).collect();
    cols.extend(joints.iter().map(|j| format!("q.{j}")));
    columns_with(cols)
}

/// Every column, `joints` where the joint columns go.
fn columns_with(joints: Vec<String>) -> Vec<String> {
    let mut c: Vec<String> = vec!["t".into(), "stance".into()];
    for group in ["com_ref", "com", "dcm_ref", "dcm", "vrp_ref", "vrp"] {
        for axis in ["x", "y", "z"] {
            c.push(format!("{group}_{axis}"));
        }
    }
    c.push("torso_tilt".into());
    for name in [
        "base_x", "base_y", "base_z", "torso_qw", "torso_qx", "torso_qy", "torso_qz",
    ] {
        c.push(name.into());
    }
    for limb in Limb::ALL {
        let n = limb.name();
        for kind in ["", "cmd_"] {
            for q in ["fx", "fy", "fz", "tx", "ty", "tz"] {
                c.push(format!("{n}_{kind}{q}"));
            }
        }
        c.push(format!("{n}_fn"));
        for axis in ["x", "y", "z"] {
            c.push(format!("{n}_p{axis}"));
        }
        c.push(format!("{n}_planned_contact"));
        c.push(format!("{n}_measured_contact"));
    }
    c.extend(joints);
    for group in ESTIMATE_GROUPS {
        for axis in ["x", "y", "z"] {
            c.push(format!("{group}_{axis}"));
        }
    }
    c.push("plan_time".into());
    c
}

/// The last column groups (x, y, z each): the plant's own CoM (m), the controller's CoM-offset
/// estimate δ̂ (m), the reference shift that follows it (m), the force observer's estimate d̂ (N).
const ESTIMATE_GROUPS: [&str; 4] = [
    "com_true",
    "estimate_com_offset",
    "estimate_com_shift",
    "estimate_force",
];

/// Writes `trajectory.csv` row by row.
pub struct CsvRecorder {
    out: BufWriter<File>,
    path: PathBuf,
    line: String,
}

impl CsvRecorder {
    /// Creates (truncates) `path` and writes the header.
    pub fn create(path: &Path) -> Result<Self, SimError> {
        Self::create_with(path, &csv_columns())
    }

    /// Creates `path` for a URDF robot with `joints` ([`csv_columns_named`]); rows are written
    /// with [`Self::write_joints`].
    pub fn create_named(path: &Path, joints: &[String]) -> Result<Self, SimError> {
        Self::create_with(path, &csv_columns_named(joints))
    }

    fn create_with(path: &Path, columns: &[String]) -> Result<Self, SimError> {
        let io = |source| SimError::Io {
            path: path.display().to_string(),
            source,
        };
        let file = File::create(path).map_err(io)?;
        let mut out = BufWriter::new(file);
        writeln!(out, "{}", columns.join(",")).map_err(io)?;
        Ok(Self {
            out,
            path: path.to_path_buf(),
            line: String::with_capacity(4096),
        })
    }

    /// Appends one sample.
    pub fn write(&mut self, s: &Sample) -> Result<(), SimError> {
        self.write_joints(s, &s.tau, &s.q)
    }

    /// Appends one sample with the joint torques `tau` and positions `q` in the joint columns
    /// (a URDF robot's, as many as the header of [`Self::create_named`] names).
    pub fn write_joints(
        &mut self,
        s: &Sample,
        tau: &[f64],
        joints: &[f64],
    ) -> Result<(), SimError> {
        use std::fmt::Write as _;
        let line = &mut self.line;
        line.clear();
        let _ = write!(line, "{},{}", s.t, s.stance);
        for v in [s.com_ref, s.com, s.dcm_ref, s.dcm, s.vrp_ref, s.vrp] {
            let _ = write!(line, ",{},{},{}", v.x, v.y, v.z);
        }
        let _ = write!(line, ",{}", s.torso_tilt);
        let (b, q) = (&s.base_position, &s.torso);
        let _ = write!(
            line,
            ",{},{},{},{},{},{},{}",
            b.x, b.y, b.z, q.w, q.i, q.j, q.k
        );
        for l in 0..NUM_LIMBS {
            for w in [&s.wrench[l], &s.wrench_cmd[l]] {
                for v in w.iter() {
                    let _ = write!(line, ",{v}");
                }
            }
            let p = &s.ee_position[l];
            let _ = write!(
                line,
                ",{},{},{},{},{},{}",
                s.normal_force[l],
                p.x,
                p.y,
                p.z,
                u8::from(s.planned_contact[l]),
                u8::from(s.measured_contact[l])
            );
        }
        for v in tau.iter().chain(joints.iter()) {
            let _ = write!(line, ",{v}");
        }
        for v in [
            s.com_true,
            s.com_offset_estimate,
            s.com_shift,
            s.force_estimate,
        ] {
            let _ = write!(line, ",{},{},{}", v.x, v.y, v.z);
        }
        let _ = write!(line, ",{}", s.plan_time);
        line.push('\n');
        self.out
            .write_all(line.as_bytes())
            .map_err(|source| SimError::Io {
                path: self.path.display().to_string(),
                source,
            })
    }

    /// Flushes the file.
    pub fn finish(mut self) -> Result<(), SimError> {
        self.out.flush().map_err(|source| SimError::Io {
            path: self.path.display().to_string(),
            source,
        })
    }
}
