//! The instance guard: the state machine check around every FMI call of a model.
//!
//! A call names the states it is allowed in as a mask ([`crate::state`]). In any other state it
//! is an illegal call sequence: fmi2Error, the log line of
//! [`crate::state::illegal_sequence`] and the Error state. Otherwise its body runs; an `Err`
//! of the body is fmi2Error with the message `"<function>: <message>"` in the log category
//! [`LogCategory::ERROR`] and the Error state (Fatal stays Fatal). A caught panic is Fatal.

use crate::logger::{LogCategory, Logger};
use crate::state::{State, illegal_sequence};
use crate::types::Status;

/// What a model's instance gives the guard: its state and its logger.
pub trait Guarded: Sized {
    /// The model's log categories.
    type Category: LogCategory;

    /// The state, for the guard to check and to move to Error or Fatal.
    fn state_mut(&mut self) -> &mut State;

    /// The importer's logger.
    fn logger(&self) -> &Logger<Self::Category>;

    /// Runs when a body fails, before the error is logged; `before` is the state the call was
    /// made in. Nothing by default.
    fn before_error(&mut self, before: State) {
        let _ = before;
    }

    /// Logs an error of `function` and enters the Error state (unless Fatal).
    fn fail(&mut self, function: &str, message: &str) -> Status {
        self.logger().log(
            Status::Error,
            Self::Category::ERROR,
            &format!("{function}: {message}"),
        );
        let state = self.state_mut();
        if *state != State::Fatal {
            *state = State::Error;
        }
        Status::Error
    }

    /// Runs `body` when the state is in `mask`; an `Err` is fmi2Error with its message.
    fn call(
        &mut self,
        function: &str,
        mask: u8,
        body: impl FnOnce(&mut Self) -> Result<Status, String>,
    ) -> Status {
        let before = *self.state_mut();
        if !before.is_in(mask) {
            let msg = illegal_sequence(mask, before);
            return self.fail(function, &msg);
        }
        match body(self) {
            Ok(s) => s,
            Err(m) => {
                self.before_error(before);
                self.fail(function, &m)
            }
        }
    }

    /// fmi2GetFMUstate of any model: `take` makes the snapshot inside the checked call (any
    /// state but Fatal); it overwrites `reuse` when the importer gave one (then `Ok(None)`).
    fn snapshot_into<S>(
        &mut self,
        reuse: Option<&mut S>,
        take: impl FnOnce(&mut Self) -> S,
    ) -> Result<Option<S>, Status> {
        let mut made = None;
        let status = self.call("fmi2GetFMUstate", crate::state::ANY_BUT_FATAL, |s| {
            let snap = take(s);
            match reuse {
                Some(r) => *r = snap,
                None => made = Some(snap),
            }
            Ok(Status::Ok)
        });
        if status == Status::Ok {
            Ok(made)
        } else {
            Err(status)
        }
    }

    /// fmi2GetRealStatus of any model: `fmi2LastSuccessfulTime` is `time` (s), every other
    /// kind is fmi2Discard.
    fn last_successful_time(
        &mut self,
        kind: i32,
        value: &mut f64,
        time: impl FnOnce(&Self) -> f64,
    ) -> Status {
        self.call(
            "fmi2GetRealStatus",
            crate::state::STEP | crate::state::TERM,
            |s| {
                if kind != crate::types::status_kind::LAST_SUCCESSFUL_TIME {
                    return Ok(Status::Discard);
                }
                *value = time(s);
                Ok(Status::Ok)
            },
        )
    }

    /// After a panic caught at the FMI boundary: the Fatal state and a log line.
    fn panicked(&mut self, function: &str, message: &str) {
        *self.state_mut() = State::Fatal;
        self.logger().log(
            Status::Fatal,
            Self::Category::FATAL,
            &format!("{function}: internal error (panic caught at the FMI boundary): {message}"),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::{INIT, INST};
    use crate::types::Fmi2CallbackFunctions;

    #[derive(Clone, Copy)]
    struct Cat;

    impl LogCategory for Cat {
        const TABLE: &'static [(&'static str, &'static str)] = &[("logStatusError", "errors")];
        const WARNING: Self = Cat;
        const ERROR: Self = Cat;
        const FATAL: Self = Cat;
        fn index(self) -> usize {
            0
        }
    }

    struct Probe {
        state: State,
        log: Logger<Cat>,
        hooked: Option<State>,
    }

    impl Guarded for Probe {
        type Category = Cat;
        fn state_mut(&mut self) -> &mut State {
            &mut self.state
        }
        fn logger(&self) -> &Logger<Cat> {
            &self.log
        }
        fn before_error(&mut self, before: State) {
            self.hooked = Some(before);
        }
    }

    fn probe(state: State) -> Probe {
        let callbacks = Fmi2CallbackFunctions::with_logger(None);
        Probe {
            state,
            log: Logger::new(callbacks, c"probe".into(), false),
            hooked: None,
        }
    }

    #[test]
    fn a_call_outside_its_mask_is_an_error_and_runs_nothing() {
        let mut p = probe(State::Instantiated);
        let mut ran = false;
        let s = p.call("fmi2Terminate", INIT, |_| {
            ran = true;
            Ok(Status::Ok)
        });
        assert_eq!(s, Status::Error);
        assert!(!ran);
        assert_eq!(p.state, State::Error);
        assert_eq!(p.hooked, None);
    }

    #[test]
    fn a_failing_body_is_an_error_after_the_hook_and_fatal_stays_fatal() {
        let mut p = probe(State::Instantiated);
        assert_eq!(p.call("f", INST, |_| Ok(Status::Discard)), Status::Discard);
        assert_eq!(p.state, State::Instantiated);
        assert_eq!(p.call("f", INST, |_| Err("no".into())), Status::Error);
        assert_eq!(
            (p.state, p.hooked),
            (State::Error, Some(State::Instantiated))
        );
        let mut p = probe(State::Instantiated);
        let s = p.call("f", INST, |q| {
            q.state = State::Fatal;
            Err("no".into())
        });
        assert_eq!((s, p.state), (Status::Error, State::Fatal));
        let mut p = probe(State::StepComplete);
        p.panicked("f", "boom");
        assert_eq!(p.state, State::Fatal);
    }
}
