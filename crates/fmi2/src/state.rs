//! The FMI 2.0 co-simulation state machine (§4.2.4): its states as bits, so that a function
//! names the states it is allowed in as a mask, and the message of an illegal call sequence.
//!
//! Every model answers a call outside its mask with fmi2Error, the log line of
//! [`illegal_sequence`] and the Error state; from Error, Reset, SetFMUstate, the getters, the
//! FMU-state functions and FreeInstance lead on; Fatal (a caught panic) is final.

/// A state of the co-simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 2,
    /// Initialized, between steps.
    StepComplete = 4,
    /// After fmi2Terminate.
    Terminated = 8,
    /// After an fmi2Error.
    Error = 16,
    /// After a caught panic.
    Fatal = 32,
}

impl State {
    /// Its name in the standard's state diagram.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    /// From its bit.
    pub fn from_bits(b: u8) -> Option<State> {
        ALL.into_iter().find(|s| *s as u8 == b)
    }

    /// Whether the state is one of `mask`.
    pub fn is_in(self, mask: u8) -> bool {
        self as u8 & mask != 0
    }
}

const ALL: [State; 6] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// Instantiated.
pub const INST: u8 = State::Instantiated as u8;
/// InitializationMode.
pub const INIT: u8 = State::InitializationMode as u8;
/// StepComplete.
pub const STEP: u8 = State::StepComplete as u8;
/// Terminated.
pub const TERM: u8 = State::Terminated as u8;
/// Error.
pub const ERR: u8 = State::Error as u8;
/// Fatal.
pub const FATAL: u8 = State::Fatal as u8;
/// Every state but Fatal (Reset, the FMU-state functions, SetDebugLogging).
pub const ANY_BUT_FATAL: u8 = INST | INIT | STEP | TERM | ERR;
/// The states in which the getters may be called.
pub const GETTERS: u8 = INIT | STEP | TERM | ERR;
/// The states in which the setters may be called.
pub const SETTERS: u8 = INST | INIT | STEP;
/// The states of fmi2GetRealOutputDerivatives.
pub const OUTPUT_DERIVATIVES: u8 = STEP | TERM | ERR;

/// The names of the states of `mask`, joined by "or".
pub fn mask_names(mask: u8) -> String {
    ALL.into_iter()
        .filter(|s| s.is_in(mask))
        .map(State::name)
        .collect::<Vec<_>>()
        .join(" or ")
}

/// The message of a call in `state` to a function allowed in `mask` only.
pub fn illegal_sequence(mask: u8, state: State) -> String {
    format!(
        "illegal call sequence: expected {}, got {}",
        mask_names(mask),
        state.name()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_name_their_states() {
        assert_eq!(mask_names(STEP | TERM), "StepComplete or Terminated");
        assert_eq!(
            illegal_sequence(INIT, State::Instantiated),
            "illegal call sequence: expected InitializationMode, got Instantiated"
        );
        assert_eq!(mask_names(0), "");
        for s in ALL {
            assert_eq!(State::from_bits(s as u8), Some(s));
        }
        assert!(!State::Fatal.is_in(ANY_BUT_FATAL));
    }
}
