//! The one table of model variables. modelDescription.xml is written from it and the getters
//! and setters dispatch through it, so the two cannot disagree. The value reference of a
//! variable is its position in [`variables`]; its ModelStructure index is that plus one.

use std::sync::OnceLock;

use mcdcm_robot::{LIMB_COUNT, Limb};

use mcdcm_fmi2::variable::Table;
pub use mcdcm_fmi2::variable::VarType;

/// The parameters of the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// `scenario`: the scenario file.
    Scenario,
    /// `seed`: seed of the planner's randomized search (−1: the scenario's own).
    Seed,
    /// `K_xi`: DCM gain (1/s).
    KXi,
    /// `plant`: which plant the FMU closes the loop with ([`PlantInterface`]).
    Plant,
    /// `controlPeriod` (s).
    ControlPeriod,
    /// `recordPath`: MCAP file the internal plant's run is recorded to (empty: none).
    RecordPath,
    /// `scriptParams`: script parameters `name=value;...` (`mcdcm plan --param`).
    ScriptParams,
    /// `margin` (m): the planner's robustness margin (−1: the scenario's `planner.margin`).
    Margin,
    /// `plant.friction` (−): Coulomb μ of every contact of the internal plant.
    Friction,
    /// `plant.massScale` (−): factor on every body's mass and inertia of the internal plant.
    MassScale,
    /// `plant.comOffset.{x,y,z}` (m): shift of the internal plant's torso CoM, torso frame.
    ComOffset(usize),
    /// `calibrate` (Boolean): the standing calibration before the plan
    /// (`mcdcm_sim::CalibrationOptions`).
    Calibrate,
}

/// The values of the `plant` parameter (Enumeration type `PlantInterface`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantInterface {
    /// 1: the built-in rapier TORO closed loop.
    Internal = 1,
    /// 2: an external plant at the CoM level (measured CoM in, CoM force and contact wrenches
    /// out).
    Com = 2,
    /// 3: an external plant at the joint level (measured base and joint state in, joint
    /// torques out).
    Joints = 3,
}

impl PlantInterface {
    /// The value of an item (1, 2, 3), if it is one.
    pub fn from_value(v: i32) -> Option<Self> {
        match v {
            1 => Some(Self::Internal),
            2 => Some(Self::Com),
            3 => Some(Self::Joints),
            _ => None,
        }
    }

    /// The item's name.
    pub fn name(self) -> &'static str {
        PLANT_INTERFACE[self as usize - 1].0
    }
}

/// Name of the Enumeration type of `plant` in the TypeDefinitions.
pub const PLANT_INTERFACE_TYPE: &str = "PlantInterface";

/// The items of `PlantInterface`, value 1, 2, 3 in order: name and description.
pub const PLANT_INTERFACE: [(&str, &str); 3] = [
    (
        "internal",
        "the plan closed loop on the built-in rapier TORO with the whole-body controller (inputs ignored)",
    ),
    (
        "com",
        "an external plant at the CoM level: measured CoM x, xdot in; reference, CoM force (13) and desired contact wrenches out",
    ),
    (
        "joints",
        "an external plant at the joint level: measured base pose and twist and joint state sensor.* in; joint torques tau.* of the whole-body controller out, one tick per doStep of controlPeriod",
    ),
];

/// Where a variable's value lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// A parameter.
    Param(Param),
    /// Input `i` of [`INPUT_COUNT`], laid out as in [`input`].
    Input(usize),
    /// A Real output, index into [`crate::controller::Outputs::reals`].
    RealOut(usize),
    /// An Integer output, index into `ints`.
    IntOut(usize),
    /// A Boolean output, index into `bools`.
    BoolOut(usize),
}

/// Which inputs an output depends on directly (the ModelStructure's `dependencies`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feedthrough {
    /// Only on time (the references).
    None,
    /// On measured x and ẋ of one axis (0, 1, 2) (`plant = com`) and on every `sensor.*` input
    /// (`plant = joints`, through the whole-body CoM).
    Axis(usize),
    /// On every input (through the wrench QP).
    All,
    /// On the `sensor.*` inputs (`plant = joints`).
    Sensors,
}

/// Which parameters an output's initial value depends on (the InitialUnknowns' dependencies,
/// besides its inputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamDeps {
    /// The plan only: `scenario`, `seed`.
    Plan,
    /// The measured state and what acts on it: `scenario`, `seed`, `K_xi`, `plant`
    /// (with the internal plant the measured state is the simulated robot's, which the gain
    /// steers; with the external plant it comes from the inputs).
    Measured,
}

/// What the table records of a variable besides the shared fields: its ModelStructure
/// dependencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Deps {
    /// Direct input dependencies (outputs).
    pub feedthrough: Feedthrough,
    /// Parameter dependencies of the initial value (outputs).
    pub param_deps: ParamDeps,
}

/// One model variable: the shared variable type with this model's slots and dependencies.
pub type Var = mcdcm_fmi2::variable::Var<Slot, Deps>;

/// Units with their SI base-unit exponents (kg, m, s, rad).
pub const UNITS: [(&str, [i32; 4]); 9] = [
    ("m", [0, 1, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("s", [0, 0, 1, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
];

/// Default of `scenario`, relative to resources/.
pub const DEFAULT_SCENARIO: &str = "scenarios/step_over.yaml";
/// Default of `K_xi` (1/s): the closed loop's on the built-in plant ([`mcdcm_sim::DEFAULT_K_XI`],
/// also `mcdcm run`'s default), so the default instance runs what `mcdcm run` runs: the paper's
/// 0.3 1/s.
pub const DEFAULT_K_XI: f64 = mcdcm_sim::DEFAULT_K_XI;
/// Default of `plant`: the built-in rapier TORO.
pub const DEFAULT_PLANT: PlantInterface = PlantInterface::Internal;
/// Default of `controlPeriod` (s).
pub const DEFAULT_CONTROL_PERIOD: f64 = 0.001;
/// Default of `margin`: −1 takes the scenario's `planner.margin`.
pub const DEFAULT_MARGIN: f64 = -1.0;
/// Default of `seed`: −1 takes the scenario's own seed.
pub const DEFAULT_SEED: i32 = -1;
/// Start value of the measured CoM input x (m): the default scenario's initial CoM x_0.
pub const INPUT_X_START: [f64; 3] = [0.03, 0.0, 0.9];
/// The inputs: the measured CoM of `plant = com`, then the measured state of `plant = joints`.
pub mod input {
    /// Measured CoM x (3, m), then ẋ (3, m/s).
    pub const COM: usize = 0;
    /// Number of CoM inputs.
    pub const COM_COUNT: usize = 6;
    /// `sensor.base.p.{x,y,z}`: torso frame origin (m).
    pub const BASE_P: usize = 6;
    /// `sensor.base.q.{w,x,y,z}`: torso orientation, unit quaternion.
    pub const BASE_Q: usize = 9;
    /// `sensor.base.v.{x,y,z}`: velocity of the torso frame origin (m/s).
    pub const BASE_V: usize = 13;
    /// `sensor.base.omega.{x,y,z}`: torso angular velocity (rad/s).
    pub const BASE_OMEGA: usize = 16;
    /// `sensor.q.<limb>.<joint>`, 24 (rad; m for `d`).
    pub const Q: usize = 19;
    /// `sensor.qd.<limb>.<joint>`, 24 (rad/s; m/s for `d`).
    pub const QD: usize = 43;
    /// `push.{fx,fy,fz}`: force on the internal plant's torso (N, world frame).
    pub const PUSH: usize = 67;
    /// Number of inputs.
    pub const COUNT: usize = 70;
    /// The `sensor.*` inputs.
    pub const SENSORS: std::ops::Range<usize> = BASE_P..PUSH;
}
/// Largest magnitude of a `push.*` component (N).
pub const MAX_PUSH: f64 = 1e4;
/// Number of inputs.
pub const INPUT_COUNT: usize = input::COUNT;

/// Real outputs: x_d (0..3), ẋ_d, ẍ_d, ξ_d, ν_d, ξ, e_ξ, f, then per limb 9 (wrench 6, p_d 3),
/// then `total`, `w_div`, then the internal plant's measurements (zero with the external
/// plant): CoM, its velocity, VRP, base position, torso quaternion (w, x, y, z) and tilt, the
/// 24 joint positions and the 24 joint torques (joint 6 l + k is joint k of limb l), and per
/// limb the measured contact wrench (6) and normal force.
pub mod real_out {
    /// x_d.
    pub const X_D: usize = 0;
    /// ẋ_d.
    pub const XDOT_D: usize = 3;
    /// ẍ_d.
    pub const XDDOT_D: usize = 6;
    /// ξ_d.
    pub const XI_D: usize = 9;
    /// ν_d.
    pub const NU_D: usize = 12;
    /// measured ξ.
    pub const XI: usize = 15;
    /// e_ξ = ξ − ξ_d.
    pub const E_XI: usize = 18;
    /// f of eq. (13).
    pub const F: usize = 21;
    /// First limb block.
    pub const LIMBS: usize = 24;
    /// Size of one limb block.
    pub const LIMB_STRIDE: usize = 9;
    /// Offset of p_d in a limb block.
    pub const P_D: usize = 6;
    /// `total`.
    pub const TOTAL: usize = LIMBS + 4 * LIMB_STRIDE;
    /// `w_div`.
    pub const W_DIV: usize = TOTAL + 1;
    /// Measured CoM of the internal plant.
    pub const PLANT_COM: usize = W_DIV + 1;
    /// Its velocity.
    pub const PLANT_COMDOT: usize = PLANT_COM + 3;
    /// VRP of the measured contact forces.
    pub const PLANT_NU: usize = PLANT_COMDOT + 3;
    /// Base (torso frame) position.
    pub const PLANT_BASE: usize = PLANT_NU + 3;
    /// Torso orientation quaternion w, x, y, z.
    pub const TORSO_Q: usize = PLANT_BASE + 3;
    /// Torso tilt.
    pub const TORSO_TILT: usize = TORSO_Q + 4;
    /// Joint positions, 6 per limb.
    pub const Q: usize = TORSO_TILT + 1;
    /// Joint torques, 6 per limb.
    pub const TAU: usize = Q + 24;
    /// First measured-wrench limb block.
    pub const MEASURED: usize = TAU + 24;
    /// Size of one measured-wrench block: fx, fy, fz, tx, ty, tz, fn.
    pub const MEASURED_STRIDE: usize = 7;
    /// `init.base.p.{x,y,z}`, `init.base.q.{w,x,y,z}`, `init.q.<limb>.<joint>` (24): the posture
    /// the controller starts from.
    pub const INIT: usize = MEASURED + 4 * MEASURED_STRIDE;
    /// Number of `init.*` outputs.
    pub const INIT_COUNT: usize = 31;
    /// `metrics.*`, in the order of [`METRICS_NAMES`](super::METRICS_NAMES): the internal
    /// plant's run so far, as `summary.json`.
    pub const METRICS: usize = INIT + INIT_COUNT;
    /// Number of `metrics.*` outputs.
    pub const METRICS_COUNT: usize = 7;
    /// `estimate.*`, in the order of [`ESTIMATE_NAMES`](super::ESTIMATE_NAMES), x, y, z each:
    /// the whole-body controller's estimates (internal and joint-level plants).
    pub const ESTIMATE: usize = METRICS + METRICS_COUNT;
    /// Number of `estimate.*` outputs.
    pub const ESTIMATE_COUNT: usize = 9;
    /// `retiming.planTime`, `retiming.delay`: the plan clock τ of the last tick and how far it
    /// lags behind the time (internal and joint-level plants).
    pub const RETIMING: usize = ESTIMATE + ESTIMATE_COUNT;
    /// Number of `retiming.*` outputs.
    pub const RETIMING_COUNT: usize = 2;
    /// Number of Real outputs.
    pub const COUNT: usize = RETIMING + RETIMING_COUNT;
    /// The internal plant's block: `PLANT_COM..COUNT`.
    pub const PLANT_BLOCK: std::ops::Range<usize> = PLANT_COM..COUNT;
}

/// Integer outputs.
pub mod int_out {
    /// `stance`.
    pub const STANCE: usize = 0;
    /// `status`.
    pub const STATUS: usize = 1;
    /// Number of Integer outputs.
    pub const COUNT: usize = 2;
}

/// Boolean outputs: `<limb>.active` (0..4), `<limb>.hasReference` (4..8),
/// `<limb>.measured_contact` (8..12), `fallen`.
pub mod bool_out {
    /// First `active`.
    pub const ACTIVE: usize = 0;
    /// First `hasReference`.
    pub const HAS_REFERENCE: usize = 4;
    /// First `measured_contact` (internal plant).
    pub const MEASURED_CONTACT: usize = 8;
    /// `fallen` (internal plant).
    pub const FALLEN: usize = 12;
    /// Number of Boolean outputs.
    pub const COUNT: usize = 13;
    /// The internal plant's block.
    pub const PLANT_BLOCK: std::ops::Range<usize> = MEASURED_CONTACT..COUNT;
}

/// `status` bit: the plan time is past the plan's end (the references rest at the last VRP).
pub const STATUS_PLAN_ENDED: i32 = 1;
/// `status` bit: the desired wrench is not realisable, |w_div| > w_div,max.
pub const STATUS_WRENCH_DIVERGENT: i32 = 2;
/// `status` bit: the wrench QP stopped without an optimum.
pub const STATUS_QP_FAILED: i32 = 4;

const AXES: [&str; 3] = ["x", "y", "z"];
const WRENCH: [&str; 6] = ["fx", "fy", "fz", "tx", "ty", "tz"];
/// The joints of a limb in `mcdcm_plant`'s order (the RRP limb of the paper with a 3-DoF wrist):
/// two revolute joints, the prismatic `d`, three wrist joints.
pub const JOINT_NAMES: [&str; 6] = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"];

pub use mcdcm_fmi2::outputs::{METRICS_NAMES, RETIMING_NAMES};

/// The `estimate.*` output groups in slot order (x, y, z each): name, unit, description.
pub const ESTIMATE_NAMES: [(&str, &str, &str); 3] = [
    (
        "comOffset",
        "m",
        "CoM-offset estimate: how far the CoM gravity acts on lies from the controller's model CoM, integrated from the moment the contacts exert about the estimated CoM less the model's own rate of angular momentum (z is not observable upright: 0 unless the calibrate parameter's torso bow found it)",
    ),
    (
        "comShift",
        "m",
        "Shift of the CoM reference that follows the CoM-offset estimate (a critically damped filter), so the real CoM is brought onto x_d",
    ),
    (
        "force",
        "N",
        "Force observer's estimate of the force on the CoM besides the commanded contact forces and the model's weight (a push, a mass error: z carries the weight the model does not know)",
    ),
];

/// The variable table, built once.
pub fn variables() -> &'static [Var] {
    static TABLE: OnceLock<Vec<Var>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The variable with value reference `vr`, if any.
pub fn by_vr(vr: u32) -> Option<&'static Var> {
    mcdcm_fmi2::variable::by_vr(variables(), vr)
}

/// The variable named `name`, if any.
pub fn by_name(name: &str) -> Option<&'static Var> {
    mcdcm_fmi2::variable::by_name(variables(), name)
}

struct Builder(Table<Slot, Deps>);

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: String,
        ty: VarType,
        causality: &'static str,
        variability: &'static str,
        start: Option<String>,
        unit: Option<&'static str>,
        description: String,
        slot: Slot,
        feedthrough: Feedthrough,
        param_deps: ParamDeps,
    ) {
        let initial = match causality {
            "output" => Some("calculated"),
            "input" => None,
            _ => Some("exact"),
        };
        self.0.push(Var {
            name,
            vr: 0,
            ty,
            causality,
            variability,
            initial,
            start,
            unit,
            min: None,
            max: None,
            description,
            slot,
            deps: Deps {
                feedthrough,
                param_deps,
            },
        });
    }

    fn param(
        &mut self,
        name: &str,
        ty: VarType,
        start: String,
        unit: Option<&'static str>,
        d: &str,
        p: Param,
    ) {
        self.push(
            name.into(),
            ty,
            "parameter",
            "fixed",
            Some(start),
            unit,
            d.into(),
            Slot::Param(p),
            Feedthrough::None,
            ParamDeps::Plan,
        );
    }

    fn out_real(
        &mut self,
        name: String,
        unit: &'static str,
        d: String,
        slot: usize,
        ft: Feedthrough,
        pd: ParamDeps,
    ) {
        self.out_real_opt(name, Some(unit), d, slot, ft, pd);
    }

    /// A Real output, `unit` None for a dimensionless one.
    fn out_real_opt(
        &mut self,
        name: String,
        unit: Option<&'static str>,
        d: String,
        slot: usize,
        ft: Feedthrough,
        pd: ParamDeps,
    ) {
        self.push(
            name,
            VarType::Real,
            "output",
            "continuous",
            None,
            unit,
            d,
            Slot::RealOut(slot),
            ft,
            pd,
        );
    }

    fn out_discrete(
        &mut self,
        name: String,
        ty: VarType,
        unit: Option<&'static str>,
        d: String,
        slot: Slot,
        ft: Feedthrough,
        pd: ParamDeps,
    ) {
        self.push(name, ty, "output", "discrete", None, unit, d, slot, ft, pd);
    }
}

fn build() -> Vec<Var> {
    use Feedthrough as Ft;
    use ParamDeps as Pd;
    let mut b = Builder(Table::new());
    b.param(
        "scenario",
        VarType::String,
        DEFAULT_SCENARIO.into(),
        None,
        "Scenario file: an absolute path, or relative to the FMU's resources/ folder",
        Param::Scenario,
    );
    b.param(
        "seed",
        VarType::Integer,
        DEFAULT_SEED.to_string(),
        None,
        "Seed of the planner's randomized search; -1 takes the scenario's own seed",
        Param::Seed,
    );
    b.param(
        "K_xi",
        VarType::Real,
        format!("{DEFAULT_K_XI:?}"),
        Some("1/s"),
        "DCM feedback gain K_xi (the same on all three axes), eqs. (7), (13), (14)",
        Param::KXi,
    );
    b.param("plant", VarType::Enumeration, (DEFAULT_PLANT as i32).to_string(), None,
        "Which plant closes the loop: 1 internal (default): the built-in rapier TORO with the whole-body controller, inputs ignored; 2 com: an external plant at the CoM level (inputs x, xdot; outputs the CoM force and contact wrenches); 3 joints: an external plant at the joint level (inputs sensor.*; outputs the joint torques tau.*)", Param::Plant);
    b.param(
        "controlPeriod",
        VarType::Real,
        format!("{DEFAULT_CONTROL_PERIOD:?}"),
        Some("s"),
        "Period of the sampled-data controller: it ticks at startTime + k controlPeriod",
        Param::ControlPeriod,
    );
    b.param(
        "recordPath",
        VarType::String,
        String::new(),
        None,
        "MCAP file (for Foxglove) to record the internal plant's run to, every tick, as mcdcm run's run.mcap: an absolute path or relative to the importer's working directory; empty: no recording. Needs plant = internal",
        Param::RecordPath,
    );
    for (i, ax) in AXES.iter().enumerate() {
        b.push(
            format!("x.{ax}"),
            VarType::Real,
            "input",
            "continuous",
            Some(format!("{:?}", INPUT_X_START[i])),
            Some("m"),
            format!("Measured CoM position x, {ax} (world frame; plant = com)"),
            Slot::Input(i),
            Ft::None,
            Pd::Plan,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.push(
            format!("xdot.{ax}"),
            VarType::Real,
            "input",
            "continuous",
            Some("0.0".into()),
            Some("m/s"),
            format!("Measured CoM velocity, {ax} (world frame; plant = com)"),
            Slot::Input(3 + i),
            Ft::None,
            Pd::Plan,
        );
    }
    let vectors: [(&str, &str, &str, usize); 5] = [
        (
            "x_d",
            "m",
            "Reference CoM position x_d, eq. (20)",
            real_out::X_D,
        ),
        (
            "xdot_d",
            "m/s",
            "Reference CoM velocity, eq. (9)",
            real_out::XDOT_D,
        ),
        (
            "xddot_d",
            "m/s2",
            "Reference CoM acceleration, eq. (12)",
            real_out::XDDOT_D,
        ),
        ("xi_d", "m", "Reference DCM xi_d, eq. (16)", real_out::XI_D),
        ("nu_d", "m", "Reference VRP nu_d, eq. (15)", real_out::NU_D),
    ];
    for (name, unit, d, slot) in vectors {
        for (i, ax) in AXES.iter().enumerate() {
            b.out_real(
                format!("{name}.{ax}"),
                unit,
                format!("{d}, {ax}"),
                slot + i,
                Ft::None,
                Pd::Plan,
            );
        }
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.out_real(
            format!("xi.{ax}"),
            "m",
            format!("Measured DCM xi = x + b xdot, eq. (1), {ax}: of the inputs x, xdot (plant = com), of the simulated robot (internal) or of the measured state sensor.* (joints)"),
            real_out::XI + i,
            Ft::Axis(i),
            Pd::Measured,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.out_real(
            format!("e_xi.{ax}"),
            "m",
            format!("DCM error xi - xi_d, {ax}"),
            real_out::E_XI + i,
            Ft::Axis(i),
            Pd::Measured,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        b.out_real(
            format!("f.{ax}"),
            "N",
            format!(
                "Desired CoM force f of eq. (13) with the gains (14) at the measured CoM, {ax}"
            ),
            real_out::F + i,
            Ft::Axis(i),
            Pd::Measured,
        );
    }
    for limb in Limb::ALL {
        let l = limb.name();
        let base = real_out::LIMBS + limb.index() * real_out::LIMB_STRIDE;
        for (k, c) in WRENCH.iter().enumerate() {
            let (unit, what) = if k < 3 {
                ("N", "force")
            } else {
                ("N.m", "torque about the contact point")
            };
            b.out_real(format!("{l}.wrench.{c}"), unit,
                format!("Desired contact wrench of {l} (the wrench QP's; with the internal plant the whole-body controller's command), {what}, world axes (zero when the limb has no contact)"),
                base + k, Ft::All, Pd::Measured);
        }
        for (i, ax) in AXES.iter().enumerate() {
            b.out_real(
                format!("{l}.p_d.{ax}"),
                "m",
                format!("End-effector reference p_d of {l}, {ax} (0 when hasReference is false)"),
                base + real_out::P_D + i,
                Ft::None,
                Pd::Plan,
            );
        }
    }
    for limb in Limb::ALL {
        let l = limb.name();
        b.out_discrete(
            format!("{l}.active"),
            VarType::Boolean,
            None,
            format!("Whether {l} is in contact in the active stance"),
            Slot::BoolOut(bool_out::ACTIVE + limb.index()),
            Ft::None,
            Pd::Plan,
        );
    }
    for limb in Limb::ALL {
        let l = limb.name();
        b.out_discrete(
            format!("{l}.hasReference"),
            VarType::Boolean,
            None,
            format!("Whether {l} has an end-effector reference now"),
            Slot::BoolOut(bool_out::HAS_REFERENCE + limb.index()),
            Ft::None,
            Pd::Plan,
        );
    }
    b.out_discrete(
        "stance".into(),
        VarType::Integer,
        None,
        "Index of the active stance (0-based): the number of contact transitions at or before now"
            .into(),
        Slot::IntOut(int_out::STANCE),
        Ft::None,
        Pd::Plan,
    );
    b.out_discrete("status".into(), VarType::Integer, None,
        "Status bits: 1 plan time past the plan's end, 2 desired wrench not realisable (|w_div| > w_div_max), 4 wrench QP failed".into(),
        Slot::IntOut(int_out::STATUS), Ft::All, Pd::Measured);
    b.out_discrete(
        "total".into(),
        VarType::Real,
        Some("s"),
        "Total duration of the plan".into(),
        Slot::RealOut(real_out::TOTAL),
        Ft::None,
        Pd::Plan,
    );
    b.out_real(
        "w_div".into(),
        "N",
        "Norm of the divergent wrench |G w - w_des| left by the wrench QP".into(),
        real_out::W_DIV,
        Ft::All,
        Pd::Measured,
    );
    plant_outputs(&mut b);
    // Last, so that the value references of the variables before it stay as they were.
    b.param(
        "scriptParams",
        VarType::String,
        String::new(),
        None,
        "Script parameters name=value separated by ';' (as mcdcm plan --param name=value), read by a Rhai scenario's param(name, default); they override a YAML script reference's params:. Empty (default): none",
        Param::ScriptParams,
    );
    // Added last so the value references of the variables before it stay.
    b.param(
        "margin",
        VarType::Real,
        format!("{DEFAULT_MARGIN:?}"),
        Some("m"),
        "Robustness margin of the planner: every sample stays feasible when the VRP moves anywhere in the square of this half-width (x, y) around the planned VRP; -1 (default) takes the scenario's planner.margin, otherwise in [0, 0.2] m",
        Param::Margin,
    );
    sensor_inputs(&mut b);
    init_outputs(&mut b);
    perturbations(&mut b);
    // Added last so the value references of the variables before it stay.
    b.param(
        "calibrate",
        VarType::Boolean,
        "false".into(),
        None,
        "Start with the standing calibration (plant = internal or joints; an error with plant = com): for 4 s the robot stands on the plan's first stance and bows its torso 4 degrees forward and back, which makes a CoM offset along the torso's z axis observable (estimate.comOffset.z); the plan then starts at 4 s, so every plan-time output is 4 s later and the run needs a stopTime 4 s longer (mcdcm run --calibrate). false (default): the plan starts at once",
        Param::Calibrate,
    );
    declare_ranges(&mut b);
    debug_assert_eq!(LIMB_COUNT, 4);
    b.0.0
}

/// The `min`/`max` attributes of the Real variables whose checks are closed intervals (or a
/// closed side of one): what an importer may show and check before it sets a value. Each bound
/// is accepted by `fmi2SetReal` and the next value beyond it refused
/// (`fmu/tests/declared_ranges_are_the_checks.rs`). `K_xi` and `controlPeriod` (> 0) and the
/// lower end of `plant.friction` (> 0) are open, so they get no attribute; `margin` is -1 or in
/// [0, 0.2] m, declared as [-1, 0.2].
fn declare_ranges(b: &mut Builder) {
    use mcdcm_plant::{COM_OFFSET_MAX, FRICTION_RANGE, MASS_SCALE_RANGE};
    let margin = mcdcm_planner::scenario::MARGIN_RANGE;
    let mut ranges: Vec<(String, Option<f64>, Option<f64>)> = vec![
        ("margin".into(), Some(-1.0), Some(margin.hi)),
        ("plant.friction".into(), None, Some(FRICTION_RANGE.1)),
        (
            "plant.massScale".into(),
            Some(MASS_SCALE_RANGE.0),
            Some(MASS_SCALE_RANGE.1),
        ),
    ];
    for ax in AXES {
        ranges.push((
            format!("plant.comOffset.{ax}"),
            Some(-COM_OFFSET_MAX),
            Some(COM_OFFSET_MAX),
        ));
    }
    for c in ["fx", "fy", "fz"] {
        ranges.push((format!("push.{c}"), Some(-MAX_PUSH), Some(MAX_PUSH)));
    }
    for (name, min, max) in ranges {
        let v =
            b.0.0
                .iter_mut()
                .find(|v| v.name == name)
                .unwrap_or_else(|| panic!("no variable {name} to give a range"));
        (v.min, v.max) = (min, max);
    }
}

/// The internal plant's perturbations (`push.*` inputs, `plant.*` model errors) and the
/// metrics of its run, added last so that the value references before them stay.
fn perturbations(b: &mut Builder) {
    for (i, c) in ["fx", "fy", "fz"].iter().enumerate() {
        b.push(
            format!("push.{c}"),
            VarType::Real,
            "input",
            "continuous",
            Some("0.0".into()),
            Some("N"),
            format!("Force on the internal plant's torso at its CoM, {}, world frame: the value at the start of each fmi2DoStep is applied constant over every tick of that step (the ticks t_k in (t, t + h]); |value| <= 1e4 N (plant = internal; ignored otherwise)", &c[1..]),
            Slot::Input(input::PUSH + i),
            Feedthrough::None,
            ParamDeps::Plan,
        );
    }
    let d = mcdcm_plant::ModelError::default();
    b.param(
        "plant.friction",
        VarType::Real,
        format!("{:?}", d.friction),
        None,
        "Coulomb friction coefficient mu of every contact of the internal plant (end-effector boxes and every environment object), in (0, 2]; a plant-only model error: the planner and controller keep their nominal model",
        Param::Friction,
    );
    b.param(
        "plant.massScale",
        VarType::Real,
        format!("{:?}", d.mass_scale),
        None,
        "Factor on the mass and inertia of every body of the internal plant (torso and every link), in [0.5, 2]; a plant-only model error: the planner and controller keep their nominal model",
        Param::MassScale,
    );
    for (i, ax) in AXES.iter().enumerate() {
        b.param(
            &format!("plant.comOffset.{ax}"),
            VarType::Real,
            format!("{:?}", d.com_offset[i]),
            Some("m"),
            &format!("Shift of the internal plant's torso centre of mass in the torso frame, {ax}, in [-0.1, 0.1] m; a plant-only model error: the planner and controller keep their nominal model"),
            Param::ComOffset(i),
        );
    }
    for (k, (name, unit, d)) in METRICS_NAMES.iter().enumerate() {
        b.out_real(
            format!("metrics.{name}"),
            unit,
            format!("{d} (internal plant; 0 with the external plant)"),
            real_out::METRICS + k,
            Feedthrough::None,
            ParamDeps::Measured,
        );
    }
    for (k, (name, unit, d)) in ESTIMATE_NAMES.iter().enumerate() {
        for (i, ax) in AXES.iter().enumerate() {
            b.out_real(
                format!("estimate.{name}.{ax}"),
                unit,
                format!("{d}, {ax}, world frame (plant = internal or joints; 0 with plant = com)"),
                real_out::ESTIMATE + 3 * k + i,
                Feedthrough::Sensors,
                ParamDeps::Measured,
            );
        }
    }
    for (k, (name, unit, d)) in RETIMING_NAMES.iter().enumerate() {
        b.out_real(
            format!("retiming.{name}"),
            unit,
            format!("{d} (plant = internal or joints; 0 with plant = com)"),
            real_out::RETIMING + k,
            Feedthrough::Sensors,
            ParamDeps::Measured,
        );
    }
}

/// The joint-level plant's inputs (`plant = joints`; ignored otherwise), start values the
/// default robot's nominal standing posture at rest.
fn sensor_inputs(b: &mut Builder) {
    let nominal = mcdcm_plant::PlantConfig::toro().nominal_posture();
    let p = nominal.base.translation.vector;
    let mut input = |name: String, start: f64, unit: Option<&'static str>, d: String, i: usize| {
        b.push(
            name,
            VarType::Real,
            "input",
            "continuous",
            Some(format!("{start:?}")),
            unit,
            format!("{d} (plant = joints; ignored otherwise)"),
            Slot::Input(i),
            Feedthrough::None,
            ParamDeps::Plan,
        );
    };
    for (i, ax) in AXES.iter().enumerate() {
        input(
            format!("sensor.base.p.{ax}"),
            p[i],
            Some("m"),
            format!("Measured position of the torso (base) frame origin, {ax}, world frame"),
            input::BASE_P + i,
        );
    }
    for (i, c) in ["w", "x", "y", "z"].iter().enumerate() {
        input(
            format!("sensor.base.q.{c}"),
            if i == 0 { 1.0 } else { 0.0 },
            None,
            format!(
                "Measured torso orientation in the world, unit quaternion (norm 1 within 1e-6), {c}"
            ),
            input::BASE_Q + i,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        input(
            format!("sensor.base.v.{ax}"),
            0.0,
            Some("m/s"),
            format!("Measured velocity of the torso frame origin, {ax}, world axes"),
            input::BASE_V + i,
        );
    }
    for (i, ax) in AXES.iter().enumerate() {
        input(
            format!("sensor.base.omega.{ax}"),
            0.0,
            Some("rad/s"),
            format!("Measured torso angular velocity, {ax}, world axes"),
            input::BASE_OMEGA + i,
        );
    }
    for limb in Limb::ALL {
        let l = limb.name();
        for (k, j) in JOINT_NAMES.iter().enumerate() {
            let unit = if *j == "d" { "m" } else { "rad" };
            input(
                format!("sensor.q.{l}.{j}"),
                nominal.q[6 * limb.index() + k],
                Some(unit),
                format!("Measured joint position {j} of {l}"),
                input::Q + 6 * limb.index() + k,
            );
        }
    }
    for limb in Limb::ALL {
        let l = limb.name();
        for (k, j) in JOINT_NAMES.iter().enumerate() {
            let unit = if *j == "d" { "m/s" } else { "rad/s" };
            input(
                format!("sensor.qd.{l}.{j}"),
                0.0,
                Some(unit),
                format!("Measured joint velocity {j} of {l}"),
                input::QD + 6 * limb.index() + k,
            );
        }
    }
}

/// The posture the whole-body controller starts from (`plant = internal` and `joints`; 0 with
/// `com`): for the importer to initialize its model with.
fn init_outputs(b: &mut Builder) {
    use Feedthrough as Ft;
    use ParamDeps as Pd;
    const WHEN: &str = "the posture the controller starts from, at rest; available after initialization (plant = internal or joints; 0 with com)";
    for (i, ax) in AXES.iter().enumerate() {
        b.out_discrete(
            format!("init.base.p.{ax}"),
            VarType::Real,
            Some("m"),
            format!("Initial position of the torso (base) frame origin, {ax}, world frame: {WHEN}"),
            Slot::RealOut(real_out::INIT + i),
            Ft::None,
            Pd::Plan,
        );
    }
    for (i, c) in ["w", "x", "y", "z"].iter().enumerate() {
        b.out_discrete(
            format!("init.base.q.{c}"),
            VarType::Real,
            None,
            format!("Initial torso orientation, unit quaternion, {c}: {WHEN}"),
            Slot::RealOut(real_out::INIT + 3 + i),
            Ft::None,
            Pd::Plan,
        );
    }
    for limb in Limb::ALL {
        let l = limb.name();
        for (k, j) in JOINT_NAMES.iter().enumerate() {
            let unit = if *j == "d" { "m" } else { "rad" };
            b.out_discrete(
                format!("init.q.{l}.{j}"),
                VarType::Real,
                Some(unit),
                format!("Initial joint position {j} of {l}: {WHEN}"),
                Slot::RealOut(real_out::INIT + 7 + 6 * limb.index() + k),
                Ft::None,
                Pd::Plan,
            );
        }
    }
}

/// The internal plant's measurements (zero, false with `plant = com`; of the measured state
/// with `plant = joints`, the contact measurements zero there).
fn plant_outputs(b: &mut Builder) {
    use Feedthrough as Ft;
    use ParamDeps as Pd;
    const ZERO: &str = "internal plant; 0 with the external plant";
    let o = mcdcm_sim::SimOptions::default();
    let vectors: [(&str, &str, &str, usize); 4] = [
        (
            "plant.com",
            "m",
            "Measured CoM x of the simulated robot",
            real_out::PLANT_COM,
        ),
        (
            "plant.comdot",
            "m/s",
            "Measured CoM velocity of the simulated robot",
            real_out::PLANT_COMDOT,
        ),
        (
            "plant.nu",
            "m",
            "Measured VRP nu = x - b^2 xddot, m xddot = sum of the measured contact forces + m g",
            real_out::PLANT_NU,
        ),
        (
            "plant.base",
            "m",
            "Position of the torso (base) frame of the simulated robot",
            real_out::PLANT_BASE,
        ),
    ];
    for (name, unit, d, slot) in vectors {
        for (i, ax) in AXES.iter().enumerate() {
            b.out_real(
                format!("{name}.{ax}"),
                unit,
                format!("{d}, {ax}, world frame ({ZERO})"),
                slot + i,
                Ft::Sensors,
                Pd::Measured,
            );
        }
    }
    for (i, c) in ["w", "x", "y", "z"].iter().enumerate() {
        b.out_real_opt(format!("torso.q.{c}"), None,
            format!("Torso orientation in the world, unit quaternion, {c} ({ZERO}, so the quaternion reads 0 0 0 0 there)"),
            real_out::TORSO_Q + i, Ft::Sensors, Pd::Measured);
    }
    b.out_real(
        "torso.tilt".into(),
        "rad",
        format!("Angle between the torso's z axis and the world's ({ZERO})"),
        real_out::TORSO_TILT,
        Ft::Sensors,
        Pd::Measured,
    );
    for limb in Limb::ALL {
        let l = limb.name();
        for (k, j) in JOINT_NAMES.iter().enumerate() {
            let unit = if *j == "d" { "m" } else { "rad" };
            b.out_real(
                format!("q.{l}.{j}"),
                unit,
                format!("Joint position {j} of {l} ({ZERO})"),
                real_out::Q + 6 * limb.index() + k,
                Ft::Sensors,
                Pd::Measured,
            );
        }
    }
    for limb in Limb::ALL {
        let l = limb.name();
        for (k, j) in JOINT_NAMES.iter().enumerate() {
            let unit = if *j == "d" { "N" } else { "N.m" };
            b.out_real(
                format!("tau.{l}.{j}"),
                unit,
                format!("Joint torque {j} of {l} applied from this tick on ({ZERO})"),
                real_out::TAU + 6 * limb.index() + k,
                Ft::Sensors,
                Pd::Measured,
            );
        }
    }
    for limb in Limb::ALL {
        let l = limb.name();
        let base = real_out::MEASURED + limb.index() * real_out::MEASURED_STRIDE;
        for (k, c) in WRENCH.iter().enumerate() {
            let (unit, what) = if k < 3 {
                ("N", "force")
            } else {
                ("N.m", "torque about the end-effector point")
            };
            b.out_real(format!("{l}.measured.{c}"), unit,
                format!("Measured contact wrench on {l} over the step that ended at this tick, {what}, world axes ({ZERO})"),
                base + k, Ft::Sensors, Pd::Measured);
        }
        b.out_real(
            format!("{l}.measured.fn"),
            "N",
            format!("Measured normal contact force on {l} ({ZERO})"),
            base + 6,
            Ft::Sensors,
            Pd::Measured,
        );
    }
    for limb in Limb::ALL {
        let l = limb.name();
        b.out_discrete(format!("{l}.measured_contact"), VarType::Boolean, None,
            format!("Whether {l} measures a normal force above the contact threshold of {} N (internal plant; false with the external plant)", o.contact_threshold),
            Slot::BoolOut(bool_out::MEASURED_CONTACT + limb.index()), Ft::Sensors, Pd::Measured);
    }
    b.out_discrete("fallen".into(), VarType::Boolean, None,
        format!("Whether the simulated robot has fallen (torso tilt above {:.0} deg or CoM farther than {} m from x_d); it stays true and the simulation goes on (internal plant; false with the external plant)", o.fall_tilt.to_degrees(), o.fall_com_error),
        Slot::BoolOut(bool_out::FALLEN), Ft::Sensors, Pd::Measured);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_output_slot_is_used_exactly_once() {
        let mut reals = [0; real_out::COUNT];
        let mut ints = [0; int_out::COUNT];
        let mut bools = [0; bool_out::COUNT];
        for v in variables() {
            match v.slot {
                Slot::RealOut(i) => reals[i] += 1,
                Slot::IntOut(i) => ints[i] += 1,
                Slot::BoolOut(i) => bools[i] += 1,
                _ => {}
            }
        }
        assert!(reals.iter().chain(&ints).chain(&bools).all(|&n| n == 1));
    }

    #[test]
    fn names_are_unique_and_vr_is_the_position() {
        let vars = variables();
        for (i, v) in vars.iter().enumerate() {
            assert_eq!(v.vr as usize, i);
            assert_eq!(by_name(&v.name).map(|w| w.vr), Some(v.vr), "{}", v.name);
        }
        assert_eq!(
            by_name("f.y").map(|v| v.slot),
            Some(Slot::RealOut(real_out::F + 1))
        );
        assert_eq!(
            by_name("tau.hand_l.gamma3").map(|v| v.slot),
            Some(Slot::RealOut(real_out::TAU + 23))
        );
        assert_eq!(
            by_name("foot_l.measured.fn").map(|v| v.slot),
            Some(Slot::RealOut(
                real_out::MEASURED + real_out::MEASURED_STRIDE + 6
            ))
        );
        assert_eq!(
            by_name("hand_l.p_d.z").map(|v| v.slot),
            Some(Slot::RealOut(
                real_out::LIMBS + 3 * real_out::LIMB_STRIDE + real_out::P_D + 2
            ))
        );
    }
}
