//! Typed errors of the contact crate, and the error kinds shared by every freightdyn face.

use std::fmt;

/// The broad class of a failure, shared by the Rust crates, the Python exception tree and the
/// C status codes, so that each face maps errors in exactly one place.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// An argument is out of its physical or numerical domain (NaN, non-positive load, ...).
    InvalidInput,
    /// A wheel or rail profile cannot be read or used.
    InvalidProfile,
    /// No wheel/rail contact exists for the requested configuration.
    ContactNotFound,
    /// An iterative solver did not reach its tolerance.
    Convergence,
    /// A vehicle model description is inconsistent.
    InvalidModel,
    /// A long computation was cancelled by the caller.
    Cancelled,
    /// A bug inside freightdyn (a caught panic); never the caller's fault.
    Internal,
}

impl ErrorKind {
    /// A short lower-case description of the kind ("invalid input", ...), for messages. The
    /// names of the matching Python exceptions and C status codes belong to those faces.
    pub const fn describe(self) -> &'static str {
        match self {
            ErrorKind::InvalidInput => "invalid input",
            ErrorKind::InvalidProfile => "invalid profile",
            ErrorKind::ContactNotFound => "no contact found",
            ErrorKind::Convergence => "no convergence",
            ErrorKind::InvalidModel => "invalid model",
            ErrorKind::Cancelled => "cancelled",
            ErrorKind::Internal => "internal error",
        }
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.describe())
    }
}

/// Errors raised by the contact computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactError {
    /// An argument is outside its domain.
    #[error("invalid input: {name} = {value}: {reason}")]
    InvalidInput {
        /// Name of the offending argument, as the API spells it.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A text argument is not one of its choices.
    #[error("invalid input: {name} = {value:?}: must be {expected}")]
    InvalidChoice {
        /// Name of the offending argument, as the API spells it.
        name: &'static str,
        /// The text that was given.
        value: String,
        /// The choices, e.g. "'auto', 'yes' or 'no'".
        expected: &'static str,
    },
    /// A profile is malformed; the message names the point or line.
    #[error("invalid profile: {0}")]
    InvalidProfile(String),
    /// No contact point could be found.
    #[error("no contact found: {0}")]
    ContactNotFound(String),
    /// An iteration did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:e})")]
    Convergence {
        /// What was being solved.
        what: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// The residual reached.
        residual: f64,
    },
    /// The caller cancelled the computation (see [`crate::cancel`]); `completed` rows or cases
    /// had finished.
    #[error("cancelled after {completed} completed rows or cases")]
    Cancelled {
        /// How much finished before the cancellation.
        completed: usize,
    },
}

impl ContactError {
    /// The error's kind, for mapping to Python exceptions and C status codes.
    pub fn kind(&self) -> ErrorKind {
        match self {
            ContactError::InvalidInput { .. } | ContactError::InvalidChoice { .. } => {
                ErrorKind::InvalidInput
            }
            ContactError::InvalidProfile(_) => ErrorKind::InvalidProfile,
            ContactError::ContactNotFound(_) => ErrorKind::ContactNotFound,
            ContactError::Convergence { .. } => ErrorKind::Convergence,
            ContactError::Cancelled { .. } => ErrorKind::Cancelled,
        }
    }
}

/// Result alias of the contact crate.
pub type Result<T, E = ContactError> = std::result::Result<T, E>;

/// Reject NaN and infinities.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ContactError::InvalidInput {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// Require a finite, strictly positive value.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ContactError::InvalidInput {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}
