//! The element library: every connection element's force law, linear gains and describing
//! functions, side by side, one module per element kind. The model description
//! ([`crate::model`]) says which elements a vehicle has and where they act; the analyses
//! ([`crate::analysis`]) ask the elements for forces or gains and know none of the physics.

pub mod friction;
pub mod scalar;
pub mod wheel_rail;

pub use scalar::ScalarLaw;
pub use wheel_rail::{WheelRailLaw, WheelRailParams};
