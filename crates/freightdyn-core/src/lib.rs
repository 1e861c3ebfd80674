//! Vehicle dynamics core of freightdyn: the model description, the element library, the analyses
//! and the numerics they share. Pure Rust; SI units throughout.
//!
//! * [`model`]: the description of a vehicle (bodies with DOFs, elements), its validation and its
//!   compilation into a [`model::compile::CompiledModel`];
//! * [`elements`]: each element's force law, linear gains and describing functions;
//! * [`analysis`]: linearisation and modal analysis;
//! * [`linalg`]: the real eigensolver, balancing, LU and assignment;
//! * [`integrate`]: fixed-step integrators with exact stick/slip switching;
//! * [`testsystems`]: small reference systems for tests and benchmarks (the forced friction
//!   oscillator, Den Hartog's solution, the benchmark wheelset), apart from the model path.

pub mod analysis;
pub mod cancel;
pub mod elements;
pub mod error;
pub mod integrate;
pub mod linalg;
pub mod model;
pub mod testsystems;
pub mod track;

pub use cancel::CancelToken;
pub use error::{CoreError, Result};
pub use freightdyn_contact::ErrorKind;
