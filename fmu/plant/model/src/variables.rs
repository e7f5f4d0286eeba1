//! The one table of ToroPlant's variables. modelDescription.xml is written from it and the
//! getters and setters dispatch through it. The value reference of a variable is its position
//! in [`variables`]; its ModelStructure index is that plus one.
//!
//! The inputs carry MultiContactDcm's output names (`tau.<limb>.<joint>`), the `sensor.*`
//! outputs MultiContactDcm's joint-mode input names, so the SSP connects equal names.

use std::sync::OnceLock;

use mcdcm_plant::NUM_JOINTS;
use mcdcm_robot::Limb;

use mcdcm_fmi2::variable::Table;
pub use mcdcm_fmi2::variable::VarType;

/// Where a variable's value lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// `scenario`: the scenario file (environment and initial posture).
    Scenario,
    /// `step`: the plant step (s).
    Step,
    /// Joint torque input `i` (`tau.*`, in the plant's joint order).
    Tau(usize),
    /// Real output `i`, laid out as in [`out`].
    Real(usize),
    /// `fallen`.
    Fallen,
}

/// One model variable: the shared variable type with ToroPlant's slots.
pub type Var = mcdcm_fmi2::variable::Var<Slot>;

/// Units with their SI base-unit exponents (kg, m, s, rad).
pub const UNITS: [(&str, [i32; 4]); 7] = [
    ("m", [0, 1, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("s", [0, 0, 1, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
];

/// Joint names of a limb, in the plant's order (MultiContactDcm's names).
pub const JOINT_NAMES: [&str; 6] = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"];
const AXES: [&str; 3] = ["x", "y", "z"];
const WRENCH: [&str; 6] = ["fx", "fy", "fz", "tx", "ty", "tz"];

/// Default of `scenario`, relative to resources/ (MultiContactDcm's default).
pub const DEFAULT_SCENARIO: &str = "scenarios/step_over.yaml";
/// Default of `step` (s): the closed loop's 1 kHz.
pub const DEFAULT_STEP: f64 = 0.001;

/// Layout of the Real outputs.
pub mod out {
    /// `sensor.base.p.{x,y,z}`: torso frame origin (m).
    pub const BASE_P: usize = 0;
    /// `sensor.base.q.{w,x,y,z}`: torso orientation.
    pub const BASE_Q: usize = 3;
    /// `sensor.base.v.{x,y,z}` (m/s).
    pub const BASE_V: usize = 7;
    /// `sensor.base.omega.{x,y,z}` (rad/s).
    pub const BASE_OMEGA: usize = 10;
    /// `sensor.q.<limb>.<joint>`, 24.
    pub const Q: usize = 13;
    /// `sensor.qd.<limb>.<joint>`, 24.
    pub const QD: usize = 37;
    /// Number of `sensor.*` outputs.
    pub const SENSOR_COUNT: usize = 61;
    /// `com.{x,y,z}`: whole-body CoM (m).
    pub const COM: usize = 61;
    /// `comdot.{x,y,z}` (m/s).
    pub const COMDOT: usize = 64;
    /// `<limb>.measured.{fx,fy,fz,tx,ty,tz,fn}`, limb by limb.
    pub const MEASURED: usize = 67;
    /// Values per limb in [`MEASURED`].
    pub const MEASURED_STRIDE: usize = 7;
    /// `torso.tilt` (rad).
    pub const TILT: usize = MEASURED + 4 * MEASURED_STRIDE;
    /// Number of Real outputs.
    pub const COUNT: usize = TILT + 1;
}

/// Every variable, in value-reference order.
pub fn variables() -> &'static [Var] {
    static VARS: OnceLock<Vec<Var>> = OnceLock::new();
    VARS.get_or_init(build)
}

/// The variable of a value reference.
pub fn by_vr(vr: u32) -> Option<&'static Var> {
    mcdcm_fmi2::variable::by_vr(variables(), vr)
}

/// The variable of a name.
pub fn by_name(name: &str) -> Option<&'static Var> {
    mcdcm_fmi2::variable::by_name(variables(), name)
}

/// The value reference of the Real output `i`.
pub fn real_output_vr(i: usize) -> u32 {
    variables()
        .iter()
        .find(|v| v.slot == Slot::Real(i))
        .map(|v| v.vr)
        .expect("every Real output is in the table")
}

fn joint_units(j: &str) -> (&'static str, &'static str, &'static str) {
    if j == "d" {
        ("m", "m/s", "N")
    } else {
        ("rad", "rad/s", "N.m")
    }
}

fn build() -> Vec<Var> {
    let mut b: Table<Slot> = Table::new();
    b.add(
        "scenario".into(),
        VarType::String,
        "parameter",
        "fixed",
        Some("exact"),
        Some(DEFAULT_SCENARIO.into()),
        None,
        "Scenario file (.yaml or .rhai), relative to the FMU's resources/ or absolute: the environment and the initial posture (MultiContactDcm's init.* for the same scenario, planned with the scenario's seed and margin)".into(),
        Slot::Scenario,
    );
    b.add(
        "step".into(),
        VarType::Real,
        "parameter",
        "fixed",
        Some("exact"),
        Some(format!("{DEFAULT_STEP:?}")),
        Some("s"),
        "Plant step: every doStep runs n >= 1 rapier steps of this length with the torques held, its h a whole multiple n step (within 1e-9 relative)".into(),
        Slot::Step,
    );
    for limb in Limb::ALL {
        let l = limb.name();
        for (k, j) in JOINT_NAMES.iter().enumerate() {
            let unit = joint_units(j).2;
            b.add(
                format!("tau.{l}.{j}"),
                VarType::Real,
                "input",
                "continuous",
                None,
                Some("0.0".into()),
                Some(unit),
                format!("Joint torque {j} of {l}, held over the next doStep (finite)"),
                Slot::Tau(6 * limb.index() + k),
            );
        }
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.real_output(
            format!("sensor.base.p.{ax}"),
            Some("m"),
            format!("Position of the torso (base) frame origin, {ax}, world frame"),
            Slot::Real(out::BASE_P + i),
        );
    }
    for (i, c) in ["w", "x", "y", "z"].iter().enumerate() {
        b.real_output(
            format!("sensor.base.q.{c}"),
            None,
            format!("Torso orientation in the world, unit quaternion, {c}"),
            Slot::Real(out::BASE_Q + i),
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.real_output(
            format!("sensor.base.v.{ax}"),
            Some("m/s"),
            format!("Velocity of the torso frame origin, {ax}, world axes"),
            Slot::Real(out::BASE_V + i),
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.real_output(
            format!("sensor.base.omega.{ax}"),
            Some("rad/s"),
            format!("Torso angular velocity, {ax}, world axes"),
            Slot::Real(out::BASE_OMEGA + i),
        );
    }
    for (kind, at, what) in [("q", out::Q, "position"), ("qd", out::QD, "velocity")] {
        for limb in Limb::ALL {
            let l = limb.name();
            for (k, j) in JOINT_NAMES.iter().enumerate() {
                let (p, v, _) = joint_units(j);
                b.real_output(
                    format!("sensor.{kind}.{l}.{j}"),
                    Some(if kind == "q" { p } else { v }),
                    format!("Joint {what} {j} of {l}"),
                    Slot::Real(at + 6 * limb.index() + k),
                );
            }
        }
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.real_output(
            format!("com.{ax}"),
            Some("m"),
            format!("Whole-body CoM, {ax}, world frame (the controller's WholeBodyCom of the state above)"),
            Slot::Real(out::COM + i),
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.real_output(
            format!("comdot.{ax}"),
            Some("m/s"),
            format!("Whole-body CoM velocity, {ax}, world axes"),
            Slot::Real(out::COMDOT + i),
        );
    }
    for limb in Limb::ALL {
        let l = limb.name();
        let base = out::MEASURED + limb.index() * out::MEASURED_STRIDE;
        for (k, c) in WRENCH.iter().enumerate() {
            let (unit, what) = if k < 3 {
                ("N", "force")
            } else {
                ("N.m", "torque about the end-effector point")
            };
            b.real_output(
                format!("{l}.measured.{c}"),
                Some(unit),
                format!("Contact wrench on {l} over the last plant step, {what}, world axes (0 before the first step)"),
                Slot::Real(base + k),
            );
        }
        b.real_output(
            format!("{l}.measured.fn"),
            Some("N"),
            format!("Normal contact force on {l} over the last plant step"),
            Slot::Real(base + 6),
        );
    }
    b.real_output(
        "torso.tilt".into(),
        Some("rad"),
        "Angle between the torso's z axis and the world's".into(),
        Slot::Real(out::TILT),
    );
    let tilt = mcdcm_sim::SimOptions::default().fall_tilt;
    b.add(
        "fallen".into(),
        VarType::Boolean,
        "output",
        "discrete",
        Some("calculated"),
        None,
        None,
        format!("Whether the torso has tilted more than {:.0} deg at a plant step so far (it stays true; the plant goes on)", tilt.to_degrees()),
        Slot::Fallen,
    );
    debug_assert_eq!(NUM_JOINTS, 24);
    b.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_output_slot_is_used_once_and_vr_is_the_position() {
        let mut reals = [0; out::COUNT];
        for (i, v) in variables().iter().enumerate() {
            assert_eq!(v.vr as usize, i);
            assert_eq!(by_name(&v.name).map(|w| w.vr), Some(v.vr), "{}", v.name);
            if let Slot::Real(k) = v.slot {
                reals[k] += 1;
            }
        }
        assert!(reals.iter().all(|&n| n == 1));
        let sensors = variables()
            .iter()
            .filter(|v| v.name.starts_with("sensor."))
            .count();
        assert_eq!(sensors, out::SENSOR_COUNT);
        assert_eq!(
            by_name("sensor.qd.hand_l.gamma3").map(|v| v.slot),
            Some(Slot::Real(out::QD + 23))
        );
    }
}
