//! One-coordinate elements: their force laws and equivalent linear gains.
//!
//! Each law acts along one coordinate d of the model (see [`crate::model`]); its force f along d
//! gives generalised forces Qᵢ = −cᵢ·f.

use super::friction::describing::{coulomb_gaussian_damping, coulomb_harmonic_damping};
use crate::analysis::linear::Excitation;
use crate::error::Result;
use std::f64::consts::PI;

/// Force law of a one-coordinate element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScalarLaw {
    /// f = k·d.
    Spring(f64),
    /// f = c·ḋ.
    Damper(f64),
    /// Coulomb friction with break-out F.
    Coulomb(f64),
    /// Dead band: (gap, stiffness).
    Clearance(f64, f64),
    /// Hardening: (k, k₃).
    Hardening(f64, f64),
}

/// Equivalent linear stiffness and damping of a one-coordinate element at an operating point
/// (amplitude or RMS `amplitude` [m] or [rad], angular frequency `frequency` [rad/s]). Coulomb
/// friction uses the friction module's gains ([`super::friction::describing`]), with the Gaussian
/// relative velocity RMS taken as ω·σ.
pub fn scalar_gains(
    law: ScalarLaw,
    excitation: Excitation,
    amplitude: f64,
    frequency: f64,
) -> Result<(f64, f64)> {
    let (x, w) = (amplitude, frequency);
    Ok(match (law, excitation) {
        (ScalarLaw::Spring(k), _) => (k, 0.0),
        (ScalarLaw::Damper(c), _) => (0.0, c),
        (ScalarLaw::Coulomb(f), Excitation::Sinusoidal) => {
            (0.0, coulomb_harmonic_damping(f, x, w)?)
        }
        (ScalarLaw::Coulomb(f), Excitation::Gaussian) => (0.0, coulomb_gaussian_damping(f, w * x)?),
        (ScalarLaw::Clearance(g, k), Excitation::Sinusoidal) => {
            if x <= g {
                (0.0, 0.0)
            } else {
                let r = g / x;
                (
                    k * (1.0 - 2.0 / PI * (r.asin() + r * (1.0 - r * r).sqrt())),
                    0.0,
                )
            }
        }
        (ScalarLaw::Clearance(g, k), Excitation::Gaussian) => {
            (k * libm::erfc(g / (x * 2f64.sqrt())), 0.0)
        }
        (ScalarLaw::Hardening(k, k3), Excitation::Sinusoidal) => (k + 0.75 * k3 * x * x, 0.0),
        (ScalarLaw::Hardening(k, k3), Excitation::Gaussian) => (k + 3.0 * k3 * x * x, 0.0),
    })
}
