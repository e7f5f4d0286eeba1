//! The variable table of a RobotDcm FMU, built from the robot's joints (tree order). The value
//! reference of a variable is its position in the table; its ModelStructure index that plus one.
//!
//! Names: `sensor.base.{p,q,v,omega}.*` as MultiContactDcm's joint mode (the base link's frame
//! instead of TORO's torso), then per URDF joint `sensor.q.<joint>`, `sensor.qd.<joint>`
//! (inputs), `tau.<joint>`, `init.q.<joint>` (outputs).

pub use mcdcm_fmi2::outputs::{METRICS_NAMES, RETIMING_NAMES};
use mcdcm_fmi2::variable::Table;
pub use mcdcm_fmi2::variable::VarType;
use mcdcm_robot::Limb;
use mcdcm_urdf::Motion;

/// Where a variable's value lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// `scenario`: the scenario file or script.
    Scenario,
    /// `scriptParams`: the script's parameters, `name=value;…`.
    ScriptParams,
    /// `seed`: the planner's seed, −1 for the scenario's.
    Seed,
    /// `K_xi` (1/s).
    KXi,
    /// `controlPeriod` (s).
    ControlPeriod,
    /// `plant`: [`PLANT_INTERNAL`] or [`PLANT_JOINTS`].
    Plant,
    /// `plant.friction` (−).
    Friction,
    /// `plant.massScale` (−).
    MassScale,
    /// `plant.comOffset.{x,y,z}` (m), by axis.
    ComOffset(usize),
    /// `calibrate`: the standing calibration before the plan (`mcdcm_sim::CalibrationOptions`).
    Calibrate,
    /// Real input `i`, laid out as in [`Layout`] (`sensor.*`).
    Input(usize),
    /// Real output `i`, laid out as in [`Layout`].
    Real(usize),
    /// `<limb>.active`, by limb index.
    Active(usize),
    /// `stance`.
    Stance,
    /// `fallen`.
    Fallen,
}

/// One model variable.
pub type Var = mcdcm_fmi2::variable::Var<Slot>;

/// Units with their SI base-unit exponents (kg, m, s, rad).
pub const UNITS: [(&str, [i32; 4]); 10] = [
    ("m", [0, 1, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("s", [0, 0, 1, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("kg", [1, 0, 0, 0]),
];

/// The `plant` Enumeration's type name (MultiContactDcm's, with the same values).
pub const PLANT_TYPE: &str = "PlantInterface";
/// `plant` = internal: the robot's own rapier tree is the plant (`mcdcm run --urdf-robot`'s
/// loop), the `sensor.*` inputs are not read.
pub const PLANT_INTERNAL: i32 = 1;
/// `plant` = joints: an external simulator's measured state in (`sensor.*`), torques out.
pub const PLANT_JOINTS: i32 = 3;
/// The items of [`PLANT_TYPE`]: name, value, description.
pub const PLANT_ITEMS: [(&str, i32, &str); 2] = [
    (
        "internal",
        PLANT_INTERNAL,
        "the robot's own URDF tree simulated by rapier inside the FMU (the loop of mcdcm run --urdf-robot); sensor.* are not read",
    ),
    (
        "joints",
        PLANT_JOINTS,
        "an external plant: its measured base and joint state in as sensor.*, the joint torques tau.* out",
    ),
];

/// Largest magnitude of a `push.*` component (N), as MultiContactDcm's.
pub const MAX_PUSH: f64 = 1e4;

/// Default of `K_xi` (1/s): the paper's.
pub const DEFAULT_K_XI: f64 = 0.3;
/// Default of `controlPeriod` (s): 1 kHz.
pub const DEFAULT_CONTROL_PERIOD: f64 = 0.001;
/// Default of `seed`: the scenario's own (as MultiContactDcm's).
pub const DEFAULT_SEED: i32 = -1;

const AXES: [&str; 3] = ["x", "y", "z"];
const QUAT: [&str; 4] = ["w", "x", "y", "z"];

/// Where each Real input and output of a robot with `joints` joints is (offsets into the
/// instance's input and output arrays).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of joints n.
    pub joints: usize,
}

impl Layout {
    /// Input `sensor.base.p.{x,y,z}` (m).
    pub const BASE_P: usize = 0;
    /// Input `sensor.base.q.{w,x,y,z}`.
    pub const BASE_Q: usize = 3;
    /// Input `sensor.base.v.{x,y,z}` (m/s).
    pub const BASE_V: usize = 7;
    /// Input `sensor.base.omega.{x,y,z}` (rad/s).
    pub const BASE_OMEGA: usize = 10;

    /// Input `sensor.q.<joint>`, n of them.
    pub fn q(&self) -> usize {
        13
    }
    /// Input `sensor.qd.<joint>`, n of them.
    pub fn qd(&self) -> usize {
        13 + self.joints
    }
    /// Input `push.{fx,fy,fz}` (N).
    pub fn push(&self) -> usize {
        13 + 2 * self.joints
    }
    /// Number of Real inputs.
    pub fn inputs(&self) -> usize {
        16 + 2 * self.joints
    }

    /// Output `tau.<joint>`, n of them.
    pub fn tau(&self) -> usize {
        0
    }
    /// Output `init.base.p.{x,y,z}`.
    pub fn init_p(&self) -> usize {
        self.joints
    }
    /// Output `init.base.q.{w,x,y,z}`.
    pub fn init_q_base(&self) -> usize {
        self.joints + 3
    }
    /// Output `init.q.<joint>`, n of them.
    pub fn init_q(&self) -> usize {
        self.joints + 7
    }
    /// Output `x.{x,y,z}` and the 3-vectors after it, in [`VECTORS`] order.
    pub fn vector(&self, k: usize) -> usize {
        2 * self.joints + 7 + 3 * k
    }
    /// Output `torso.tilt` (rad).
    pub fn tilt(&self) -> usize {
        self.vector(VECTORS.len())
    }
    /// Output `t_plan` (s).
    pub fn plan_time(&self) -> usize {
        self.tilt() + 1
    }
    /// Output `total` (s).
    pub fn total(&self) -> usize {
        self.tilt() + 2
    }
    /// Output `metrics.*`, in [`METRICS_NAMES`] order (the internal plant's run).
    pub fn metrics(&self) -> usize {
        self.tilt() + 3
    }
    /// Output `retiming.*`, in [`RETIMING_NAMES`] order.
    pub fn retiming(&self) -> usize {
        self.metrics() + METRICS_NAMES.len()
    }
    /// Number of Real outputs.
    pub fn outputs(&self) -> usize {
        self.retiming() + RETIMING_NAMES.len()
    }
}

/// The 3-vector outputs after `init.*`: name, unit, description.
pub const VECTORS: [(&str, &str, &str); 8] = [
    (
        "x",
        "m",
        "Whole-body CoM of the controller's model of the measured state, world frame",
    ),
    ("xdot", "m/s", "Its velocity"),
    (
        "x_d",
        "m",
        "Desired CoM x_d(t) of the plan on the re-timed clock",
    ),
    ("xi", "m", "Measured DCM xi = x + b xdot (1)"),
    ("xi_d", "m", "Desired DCM xi_d(t)"),
    ("nu_d", "m", "Desired VRP nu_d(t)"),
    (
        "estimate.com_offset",
        "m",
        "Estimated offset of the CoM gravity acts on from the model's (horizontal; z = 0)",
    ),
    (
        "estimate.force",
        "N",
        "Force observer: force on the CoM besides the commanded contact forces and gravity",
    ),
];

/// `name` as a part of a structured FMI name: itself when it is an identifier
/// (letter or `_`, then letters, digits, `_`), else quoted. A name with a quote, a backslash
/// or a control character is an error naming it.
pub fn name_part(name: &str) -> Result<String, String> {
    let mut chars = name.chars();
    let identifier = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if identifier {
        return Ok(name.to_string());
    }
    if name.is_empty()
        || name
            .chars()
            .any(|c| c == '\'' || c == '\\' || c.is_control())
    {
        return Err(format!(
            "joint name {name:?} cannot be an FMI variable name (empty, or with a quote, a backslash or a control character)"
        ));
    }
    Ok(format!("'{name}'"))
}

fn joint_units(m: Motion) -> (&'static str, &'static str, &'static str) {
    match m {
        Motion::Revolute => ("rad", "rad/s", "N.m"),
        Motion::Prismatic => ("m", "m/s", "N"),
    }
}

/// Appends the Real input `sensor.*` number `i`, continuous, starting at `start`.
fn input(
    b: &mut Table<Slot>,
    name: String,
    start: f64,
    unit: Option<&'static str>,
    d: String,
    i: usize,
) {
    let start = Some(format!("{start:?}"));
    b.add(
        name,
        VarType::Real,
        "input",
        "continuous",
        None,
        start,
        unit,
        d,
        Slot::Input(i),
    );
}

/// The table of a robot named `robot` with `joints` (URDF name and motion, tree order);
/// `scenario` is the default of the `scenario` parameter.
pub fn build(robot: &str, joints: &[(String, Motion)], scenario: &str) -> Result<Vec<Var>, String> {
    let n = joints.len();
    let l = Layout { joints: n };
    let parts: Vec<String> = joints
        .iter()
        .map(|(name, _)| name_part(name))
        .collect::<Result<_, _>>()?;
    let mut b: Table<Slot> = Table::new();
    b.add(
        "scenario".into(),
        VarType::String,
        "parameter",
        "fixed",
        Some("exact"),
        Some(scenario.into()),
        None,
        format!("Scenario (.yaml) or script (.rhai), relative to the FMU's resources/ or absolute, planned on {robot}'s derived model at initialization"),
        Slot::Scenario,
    );
    b.add(
        "scriptParams".into(),
        VarType::String,
        "parameter",
        "fixed",
        Some("exact"),
        Some(String::new()),
        None,
        "Parameters of a script scenario, name=value entries separated by ';' (as mcdcm plan --param)".into(),
        Slot::ScriptParams,
    );
    b.add(
        "seed".into(),
        VarType::Integer,
        "parameter",
        "fixed",
        Some("exact"),
        Some(DEFAULT_SEED.to_string()),
        None,
        "Seed of the planner's randomized search; -1 takes the scenario's own seed (as mcdcm run without --seed)".into(),
        Slot::Seed,
    );
    b.add(
        "plant".into(),
        VarType::Enumeration,
        "parameter",
        "fixed",
        Some("exact"),
        Some(PLANT_INTERNAL.to_string()),
        None,
        "The plant the controller closes the loop with: 1 internal (the robot's rapier tree), 3 joints (an external simulator's state in sensor.*)".into(),
        Slot::Plant,
    );
    b.add(
        "K_xi".into(),
        VarType::Real,
        "parameter",
        "fixed",
        Some("exact"),
        Some(format!("{DEFAULT_K_XI:?}")),
        Some("1/s"),
        "DCM gain K_xi of (13), (14), > 0".into(),
        Slot::KXi,
    );
    b.add(
        "controlPeriod".into(),
        VarType::Real,
        "parameter",
        "fixed",
        Some("exact"),
        Some(format!("{DEFAULT_CONTROL_PERIOD:?}")),
        Some("s"),
        "Control period: every doStep is one tick of this length, h = controlPeriod (within 1e-9 relative), in (0, 0.01]".into(),
        Slot::ControlPeriod,
    );
    for (i, ax) in AXES.iter().enumerate() {
        input(
            &mut b,
            format!("sensor.base.p.{ax}"),
            0.0,
            Some("m"),
            format!("Measured position of the base link's frame origin, {ax}, world frame (Z up)"),
            Layout::BASE_P + i,
        );
    }
    for (i, c) in QUAT.iter().enumerate() {
        input(
            &mut b,
            format!("sensor.base.q.{c}"),
            if i == 0 { 1.0 } else { 0.0 },
            None,
            format!("Measured orientation of the base link in the world, unit quaternion, {c}"),
            Layout::BASE_Q + i,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        input(
            &mut b,
            format!("sensor.base.v.{ax}"),
            0.0,
            Some("m/s"),
            format!("Measured velocity of the base frame origin, {ax}, world axes"),
            Layout::BASE_V + i,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        input(
            &mut b,
            format!("sensor.base.omega.{ax}"),
            0.0,
            Some("rad/s"),
            format!("Measured angular velocity of the base link, {ax}, world axes"),
            Layout::BASE_OMEGA + i,
        );
    }
    for (kind, at, what) in [("q", l.q(), "position"), ("qd", l.qd(), "velocity")] {
        for (k, ((name, motion), part)) in joints.iter().zip(&parts).enumerate() {
            let (p, v, _) = joint_units(*motion);
            input(
                &mut b,
                format!("sensor.{kind}.{part}"),
                0.0,
                Some(if kind == "q" { p } else { v }),
                format!("Measured {what} of joint {name}"),
                at + k,
            );
        }
    }
    for (k, ((name, motion), part)) in joints.iter().zip(&parts).enumerate() {
        b.real_output(
            format!("tau.{part}"),
            Some(joint_units(*motion).2),
            format!("Torque (force for a prismatic joint) commanded on joint {name} for the next control period"),
            Slot::Real(l.tau() + k),
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.real_output(
            format!("init.base.p.{ax}"),
            Some("m"),
            format!("Initial base position, {ax}: the robot at rest where the plan starts (set the plant's state to init.*)"),
            Slot::Real(l.init_p() + i),
        );
    }
    for (i, c) in QUAT.iter().enumerate() {
        b.real_output(
            format!("init.base.q.{c}"),
            None,
            format!("Initial base orientation, unit quaternion, {c}"),
            Slot::Real(l.init_q_base() + i),
        );
    }
    for (k, ((name, motion), part)) in joints.iter().zip(&parts).enumerate() {
        b.real_output(
            format!("init.q.{part}"),
            Some(joint_units(*motion).0),
            format!("Initial position of joint {name}"),
            Slot::Real(l.init_q() + k),
        );
    }
    for (k, (name, unit, what)) in VECTORS.iter().enumerate() {
        for (i, ax) in AXES.iter().enumerate() {
            b.real_output(
                format!("{name}.{ax}"),
                Some(unit),
                format!("{what}, {ax}"),
                Slot::Real(l.vector(k) + i),
            );
        }
    }
    b.real_output(
        "torso.tilt".into(),
        Some("rad"),
        "Angle between the base link's upright z axis and the world's".into(),
        Slot::Real(l.tilt()),
    );
    b.real_output(
        "t_plan".into(),
        Some("s"),
        "Plan time of the reference: the communication point's time since the start, less the re-timing's waits".into(),
        Slot::Real(l.plan_time()),
    );
    b.real_output(
        "total".into(),
        Some("s"),
        "Total duration of the plan".into(),
        Slot::Real(l.total()),
    );
    for (k, (name, unit, d)) in METRICS_NAMES.iter().enumerate() {
        b.real_output(
            format!("metrics.{name}"),
            Some(unit),
            format!("{d}; here tick k is the one of the current communication point (plant = internal; 0, and fallTime -1, with plant = joints)"),
            Slot::Real(l.metrics() + k),
        );
    }
    for (k, (name, unit, d)) in RETIMING_NAMES.iter().enumerate() {
        b.real_output(
            format!("retiming.{name}"),
            Some(unit),
            (*d).into(),
            Slot::Real(l.retiming() + k),
        );
    }
    for limb in Limb::ALL {
        b.add(
            format!("{}.active", limb.name()),
            VarType::Boolean,
            "output",
            "discrete",
            Some("calculated"),
            None,
            None,
            format!(
                "Whether the schedule has {} in contact (loaded or ramping) now",
                limb.name()
            ),
            Slot::Active(limb.index()),
        );
    }
    b.add(
        "stance".into(),
        VarType::Integer,
        "output",
        "discrete",
        Some("calculated"),
        None,
        None,
        "Index of the active stance (0-based) at the plan time t_plan".into(),
        Slot::Stance,
    );
    let o = mcdcm_sim::SimOptions::default();
    b.add(
        "fallen".into(),
        VarType::Boolean,
        "output",
        "discrete",
        Some("calculated"),
        None,
        None,
        format!(
            "Whether the controller found the robot fallen (tilt above {:.0} deg or CoM farther than {} m from x_d); it stays true and the controller holds the posture it fell in",
            o.fall_tilt.to_degrees(),
            o.fall_com_error
        ),
        Slot::Fallen,
    );
    perturbations(&mut b, &l);
    // Last, so the value references of the variables before it stay.
    b.add(
        "calibrate".into(),
        VarType::Boolean,
        "parameter",
        "fixed",
        Some("exact"),
        Some("false".into()),
        None,
        "Start with the standing calibration: for 4 s the robot stands on the plan's first stance and bows its base link 4 degrees forward and back, which makes a CoM offset along its upright z axis observable (estimate.comOffset.z); the plan then starts at 4 s, so every plan-time output is 4 s later and the run needs a stopTime 4 s longer (mcdcm run --urdf-robot --calibrate). false (default): the plan starts at once".into(),
        Slot::Calibrate,
    );
    Ok(b.0)
}

/// The internal plant's model errors (`plant.*`, MultiContactDcm's names) and the `push.*`
/// inputs, last in the table.
fn perturbations(b: &mut Table<Slot>, l: &Layout) {
    let d = mcdcm_plant::ModelError::default();
    let (mu, scale) = (mcdcm_plant::FRICTION_RANGE, mcdcm_plant::MASS_SCALE_RANGE);
    let mut param =
        |name: String, start: f64, unit, what: String, slot, range: (Option<f64>, Option<f64>)| {
            let start = Some(format!("{start:?}"));
            b.add(
                name,
                VarType::Real,
                "parameter",
                "fixed",
                Some("exact"),
                start,
                unit,
                what,
                slot,
            );
            let v = b.0.last_mut().expect("just added");
            (v.min, v.max) = range;
        };
    param(
        "plant.friction".into(),
        d.friction,
        None,
        format!(
            "Coulomb friction coefficient mu of every contact of the internal plant, in ({}, {}]; a plant-only model error: the planner and controller keep their nominal model (plant = internal)",
            mu.0, mu.1
        ),
        Slot::Friction,
        (None, Some(mu.1)),
    );
    param(
        "plant.massScale".into(),
        d.mass_scale,
        None,
        format!(
            "Factor on every body's mass and inertia of the internal plant, in [{}, {}]; the controller keeps its model (plant = internal)",
            scale.0, scale.1
        ),
        Slot::MassScale,
        (Some(scale.0), Some(scale.1)),
    );
    for (i, ax) in AXES.iter().enumerate() {
        param(
            format!("plant.comOffset.{ax}"),
            0.0,
            Some("m"),
            format!(
                "Shift of the internal plant's whole-body CoM, {ax}, in the base frame (the base body's CoM moved by M / m_base times it), within +-{} m; the controller keeps its model (plant = internal)",
                mcdcm_plant::COM_OFFSET_MAX
            ),
            Slot::ComOffset(i),
            (
                Some(-mcdcm_plant::COM_OFFSET_MAX),
                Some(mcdcm_plant::COM_OFFSET_MAX),
            ),
        );
    }
    for (i, c) in ["fx", "fy", "fz"].iter().enumerate() {
        input(
            b,
            format!("push.{c}"),
            0.0,
            Some("N"),
            format!(
                "Force on the internal plant's base body at its CoM, {}, world frame: the value set before a doStep acts over that step; |value| <= 1e4 N (plant = internal; not read otherwise)",
                &c[1..]
            ),
            l.push() + i,
        );
        let v = b.0.last_mut().expect("just added");
        (v.min, v.max) = (Some(-MAX_PUSH), Some(MAX_PUSH));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_are_not_identifiers_are_quoted_and_bad_ones_refused() {
        assert_eq!(name_part("leg_left_1_joint").unwrap(), "leg_left_1_joint");
        assert_eq!(name_part("r-hip 1").unwrap(), "'r-hip 1'");
        assert_eq!(name_part("1st").unwrap(), "'1st'");
        assert!(name_part("a'b").unwrap_err().contains("a'b"));
        assert!(name_part("").is_err());
    }

    #[test]
    fn every_slot_is_used_once_and_vr_is_the_position() {
        let joints = vec![
            ("hip".to_string(), Motion::Revolute),
            ("knee-1".to_string(), Motion::Prismatic),
        ];
        let t = build("R", &joints, "scenarios/x.yaml").unwrap();
        let l = Layout { joints: 2 };
        let mut inputs = vec![0; l.inputs()];
        let mut reals = vec![0; l.outputs()];
        for (i, v) in t.iter().enumerate() {
            assert_eq!(v.vr as usize, i);
            match v.slot {
                Slot::Input(k) => inputs[k] += 1,
                Slot::Real(k) => reals[k] += 1,
                _ => {}
            }
        }
        assert!(inputs.iter().all(|&n| n == 1), "{inputs:?}");
        assert!(reals.iter().all(|&n| n == 1), "{reals:?}");
        let find = |n: &str| t.iter().find(|v| v.name == n).map(|v| (v.slot, v.unit));
        assert_eq!(
            find("sensor.qd.'knee-1'"),
            Some((Slot::Input(l.qd() + 1), Some("m/s")))
        );
        assert_eq!(find("tau.hip"), Some((Slot::Real(0), Some("N.m"))));
        assert_eq!(find("tau.'knee-1'"), Some((Slot::Real(1), Some("N"))));
        assert_eq!(find("total"), Some((Slot::Real(l.total()), Some("s"))));
    }
}
