//! Track irregularities: spectra, random realisations and the tools they need.
//!
//! * [`spectrum`]: one-sided spatial power spectral densities of the four irregularities
//!   (alignment, vertical profile, cross-level, gauge): the FRA classes 1–6, the ERRI / ORE B176
//!   low and high disturbance spectra, and user spectra (log-log tables, rational functions).
//! * [`synth`]: realisations of one or several channels from their spectra over a wavelength band,
//!   by a sum of cosines with random phases or by an inverse FFT, from a seed.
//! * [`rng`]: the small portable random number generator (SplitMix64 seeding xoshiro256**) that
//!   makes a seed give the same track bit for bit on every machine.
//! * [`fft`]: a scalar radix-2 FFT with twiddles from the `libm` crate, for the same reason.
//!
//! Conventions: Ω is the spatial angular frequency \[rad/m\]; spectra are one-sided in Ω, in
//! \[m²/(rad/m)\], so that the variance over a band is ∫ S(Ω) dΩ. Irregularities are in metres in the
//! track frame of `docs/conventions.md` (x forward, y right, z down).

pub mod fft;
pub mod rng;
pub mod spectrum;
pub mod synth;

use freightdyn_contact::ErrorKind;

/// Errors of the track module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrackError {
    /// An argument is out of its domain; the message names it, its value and what was expected.
    #[error("{0}")]
    InvalidInput(String),
    /// The caller cancelled a synthesis.
    #[error("track synthesis cancelled")]
    Cancelled,
}

impl TrackError {
    /// The error's kind, for mapping to Python exceptions and C status codes.
    pub fn kind(&self) -> ErrorKind {
        match self {
            TrackError::InvalidInput(_) => ErrorKind::InvalidInput,
            TrackError::Cancelled => ErrorKind::Cancelled,
        }
    }
}

/// Result alias of the track module.
pub type Result<T, E = TrackError> = std::result::Result<T, E>;

pub(crate) fn invalid(message: String) -> TrackError {
    TrackError::InvalidInput(message)
}
