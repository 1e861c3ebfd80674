//! Vehicle dynamics core of freightdyn: force elements, vehicle models, integrators and
//! linearisation. Pure Rust; SI units throughout.
//!
//! This crate starts with the shared error type and the cancellation token that long runs poll;
//! the models arrive with their issues.

pub mod cancel;
pub mod error;
pub mod friction;
pub mod integrate;
pub mod model;
pub mod studies;
pub mod track;

pub use cancel::CancelToken;
pub use error::{CoreError, Result};
pub use freightdyn_contact::ErrorKind;
