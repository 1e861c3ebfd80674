//! Typed errors of the vehicle-dynamics core.

use freightdyn_contact::{ContactError, ErrorKind};

/// Errors raised by models, integrators and analyses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A contact computation failed.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// A model description is inconsistent (unknown body, DOF index out of range, ...).
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// A named argument (a vehicle name, a configuration, a parameter) is not one of the accepted
    /// ones; the message names it, its value and what was expected.
    #[error("invalid input: {0}")]
    InvalidArgument(String),
    /// An argument is out of its domain.
    #[error("invalid input: {name} = {value}: {reason}")]
    InvalidInput {
        /// Name of the offending argument.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// An iterative computation did not converge.
    #[error("{what} did not converge at speed {speed} m/s")]
    Convergence {
        /// What was being computed.
        what: &'static str,
        /// The forward speed at which it failed \[m/s\].
        speed: f64,
    },
    /// A fixed step is above the stability limit of the explicit method for the system.
    #[error(
        "step {step:e} s is above the stability limit {limit:e} s of {method} for this system"
    )]
    StepTooLarge {
        /// The step asked for \[s\].
        step: f64,
        /// The largest stable step \[s\].
        limit: f64,
        /// The method's name.
        method: &'static str,
    },
    /// The state of an integration stopped being finite (the solution diverged).
    #[error("the solution became non-finite ({value}) at t = {time} s")]
    NonFinite {
        /// Time of the check that found it \[s\].
        time: f64,
        /// The offending value.
        value: f64,
    },
    /// A continuation or iterative analysis stopped before its end; the message says where (the
    /// amplitude, speed, ...) and why. The analysis keeps what it found up to there.
    #[error("{0}")]
    Stopped(String),
    /// The caller cancelled a long computation; `completed` steps or cases were kept.
    #[error("cancelled after {completed} completed steps")]
    Cancelled {
        /// How much finished before the cancellation.
        completed: usize,
    },
    /// An adaptive integrator's step fell to round-off of the time (a singularity, or an
    /// event function that cannot be resolved).
    #[error("the adaptive step fell to {step:e} s at t = {time} s (round-off of the time)")]
    StepUnderflow {
        /// Time reached \[s\].
        time: f64,
        /// The step size at failure \[s\].
        step: f64,
    },
    /// An adaptive integrator used up its allowance of steps before the end time.
    #[error(
        "the adaptive integrator took its maximum of {steps} steps and reached only t = {time} s"
    )]
    TooManySteps {
        /// Time reached \[s\].
        time: f64,
        /// Steps taken.
        steps: usize,
    },
    /// Events kept switching at one instant without the time advancing (chattering).
    #[error("{events} events at t = {time} s without the time advancing (chattering)")]
    EventChatter {
        /// Time of the events \[s\].
        time: f64,
        /// Events counted there.
        events: usize,
    },
}

impl CoreError {
    /// The error's kind, for mapping to Python exceptions and C status codes.
    pub fn kind(&self) -> ErrorKind {
        match self {
            CoreError::Contact(e) => e.kind(),
            CoreError::InvalidModel(_) => ErrorKind::InvalidModel,
            CoreError::Convergence { .. } => ErrorKind::Convergence,
            CoreError::InvalidInput { .. }
            | CoreError::InvalidArgument(_)
            | CoreError::StepTooLarge { .. } => ErrorKind::InvalidInput,
            CoreError::NonFinite { .. } | CoreError::Stopped(_) => ErrorKind::Convergence,
            CoreError::StepUnderflow { .. }
            | CoreError::TooManySteps { .. }
            | CoreError::EventChatter { .. } => ErrorKind::Convergence,
            CoreError::Cancelled { .. } => ErrorKind::Cancelled,
        }
    }
}

/// Result alias of the core crate.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_pass_through() {
        let e: CoreError = ContactError::ContactNotFound("flange climb".into()).into();
        assert_eq!(e.kind(), ErrorKind::ContactNotFound);
        assert_eq!(
            CoreError::InvalidModel("x".into()).kind(),
            ErrorKind::InvalidModel
        );
        assert_eq!(
            CoreError::Cancelled { completed: 3 }.kind(),
            ErrorKind::Cancelled
        );
    }
}
