//! FMU states of RobotDcm, in memory only: a snapshot is a copy of everything that makes an
//! instance's future — state machine, parameters, inputs, clock, the plan and the controller
//! with its committed state — so restoring one continues bit-identically. They are not
//! serialized (`canSerializeFMUstate="false"`): fmi2SerializeFMUstate is fmi2Error saying so.

use mcdcm_fmi2::{ModelSnapshot, State};

use crate::instance::{Built, Clock, Instance, Params};

/// Magic number of a RobotDcm FMU state ("ROBOTST1").
pub const SNAPSHOT_MAGIC: u64 = 0x524f_424f_5453_5431;

/// A saved FMU state.
#[derive(Clone)]
pub struct Snapshot {
    /// [`SNAPSHOT_MAGIC`]: first, so a pointer can be checked.
    pub magic: u64,
    state: State,
    params: Params,
    inputs: Vec<f64>,
    clock: Clock,
    ticks: u64,
    built: Option<Box<Built>>,
    outputs: Vec<f64>,
    outputs_valid: bool,
    active: [bool; 4],
    stance: i32,
}

impl Snapshot {
    /// The state of `inst` now.
    pub fn of(inst: &Instance) -> Snapshot {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            state: inst.state,
            params: inst.params.clone(),
            inputs: inst.inputs.clone(),
            clock: inst.clock,
            ticks: inst.ticks,
            built: inst.built.clone(),
            outputs: inst.outputs.clone(),
            outputs_valid: inst.outputs_valid,
            active: inst.active,
            stance: inst.stance,
        }
    }

    /// Puts this state into `inst`.
    pub fn restore_into(&self, inst: &mut Instance) {
        inst.state = self.state;
        inst.params = self.params.clone();
        inst.inputs.clone_from(&self.inputs);
        inst.clock = self.clock;
        inst.ticks = self.ticks;
        inst.built = self.built.clone();
        inst.outputs.clone_from(&self.outputs);
        inst.outputs_valid = self.outputs_valid;
        inst.active = self.active;
        inst.stance = self.stance;
    }
}

impl ModelSnapshot for Snapshot {
    fn is_ours(&self) -> bool {
        self.magic == SNAPSHOT_MAGIC
    }

    fn check_serializable(&self) -> Result<(), String> {
        Err("RobotDcm keeps FMU states in memory only (canSerializeFMUstate=\"false\")".into())
    }

    fn serialize(&self) -> Vec<u8> {
        Vec::new()
    }

    fn deserialize(_bytes: &[u8]) -> Result<Self, String> {
        Err("RobotDcm keeps FMU states in memory only (canSerializeFMUstate=\"false\")".into())
    }
}
