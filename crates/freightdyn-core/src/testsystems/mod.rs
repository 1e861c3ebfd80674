//! Test and benchmark systems of the friction study (not vehicle models).
//!
//! * [`den_hartog`]: Den Hartog's exact non-stop steady state of the forced oscillator with
//!   Coulomb friction (the independent reference).
//! * [`oscillator`]: the report's one-degree-of-freedom forced spring–mass with one friction
//!   element, and the steady-state measurement.
//! * [`wheelset`]: a four-state wheelset with one lateral slider, for the integrator benchmark.

pub mod den_hartog;
pub mod oscillator;
pub mod wheelset;
