//! Den Hartog's exact steady state of a harmonically forced spring–mass system with Coulomb
//! friction, for motion without stops.
//!
//! m·ẍ + k·x + F·sgn(ẋ) = P·cos(ωt). With r = ω/ω_n, x_st = P/k and μ = F/P, Den Hartog
//! (*Forced vibrations with combined Coulomb and viscous friction*, Trans. ASME APM-53-9, 1931)
//! found the symmetric non-stop motion: on each half period the friction force is constant, the
//! motion is linear, and matching x(0) = −X, ẋ(0) = 0, x(π/ω) = X, ẋ(π/ω) = 0 gives
//!
//! X/x_st = √(V² − μ²U²), V = 1/(1 − r²), U = sin(π/r)/(r·(1 + cos(π/r))),
//!
//! with the forcing phase φ at the lower turning point fixed by V·sin φ = μ·U and
//! V·cos φ = −X/x_st (our derivation of the same matching conditions). On that half period
//!
//! x(τ)/x_st = μ·cos(ω_n τ) + r·μ·U·sin(ω_n τ) + V·cos(ωτ + φ) − μ.
//!
//! The phase lag θ of the displacement behind the force is measured from a force maximum to the
//! next displacement maximum: θ = atan2(−μU/V, (X/x_st)/V), in (−π, π].
//!
//! The solution is a non-stop motion only if (a) V² > μ²U², (b) the mass breaks away at the
//! turning point, i.e. the spring and applied forces there exceed F, which reduces to
//! (X/x_st)·r² > μ, and (c) the velocity stays positive on the whole half period; (c) is checked
//! here on 4000 points of the half period. Where any fails, the steady motion has stops and this
//! module gives no value (use a converged simulation instead).

use crate::error::{CoreError, Result};
use std::f64::consts::PI;

/// Den Hartog's steady non-stop motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenHartog {
    /// Amplitude ratio X/x_st \[-\].
    pub amplitude_ratio: f64,
    /// Phase lag θ of the displacement maximum behind the force maximum \[rad\], in (−π, π].
    pub phase_lag: f64,
    /// Forcing phase φ at the lower turning point x = −X \[rad\]: the force there is P·cos φ.
    pub turning_phase: f64,
}

/// Den Hartog's non-stop steady state at frequency ratio r = ω/ω_n > 0 \[-\] and friction ratio
/// μ = F/P ≥ 0 \[-\]; `Ok(None)` where the steady motion has stops (or at resonance, r = 1, where
/// it grows without bound for μ < π/4).
pub fn den_hartog(frequency_ratio: f64, friction_ratio: f64) -> Result<Option<DenHartog>> {
    let r = frequency_ratio;
    let mu = friction_ratio;
    if !(r.is_finite() && r > 0.0) {
        return Err(CoreError::InvalidInput {
            name: "frequency_ratio",
            value: r,
            reason: "must be positive and finite",
        });
    }
    if !(mu.is_finite() && mu >= 0.0) {
        return Err(CoreError::InvalidInput {
            name: "friction_ratio",
            value: mu,
            reason: "must be non-negative and finite",
        });
    }
    if (r - 1.0).abs() < 1e-9 {
        return Ok(None);
    }
    let v = 1.0 / (1.0 - r * r);
    let (s, c) = (PI / r).sin_cos();
    if 1.0 + c <= 1e-12 {
        // U is infinite (r = 1/(2n+1)): no non-stop motion with friction.
        return Ok(if mu == 0.0 { Some(linear(r, v)) } else { None });
    }
    let u = s / (r * (1.0 + c));
    let xi2 = v * v - mu * mu * u * u;
    if xi2 <= 0.0 {
        return Ok(None);
    }
    let xi = xi2.sqrt();
    if mu > 0.0 && xi * r * r <= mu {
        return Ok(None);
    }
    let sin_phi = mu * u / v;
    let cos_phi = -xi / v;
    let phi = sin_phi.atan2(cos_phi);
    if mu > 0.0 {
        // Velocity on the half period, in units of x_st·ω_n.
        let n = 4000;
        let tau = PI / r; // half period in units of 1/ω_n
        for i in 1..n {
            let t = tau * i as f64 / n as f64;
            let vel = -mu * t.sin() + r * mu * u * t.cos() - v * r * (r * t + phi).sin();
            if vel <= 0.0 {
                return Ok(None);
            }
        }
    }
    Ok(Some(DenHartog {
        amplitude_ratio: xi,
        phase_lag: (-mu * u / v).atan2(xi / v),
        turning_phase: phi,
    }))
}

fn linear(_r: f64, v: f64) -> DenHartog {
    DenHartog {
        amplitude_ratio: v.abs(),
        phase_lag: if v > 0.0 { 0.0 } else { PI },
        turning_phase: if v > 0.0 { PI } else { 0.0 },
    }
}

/// Displacement x/x_st of Den Hartog's motion at time τ·ω_n after the lower turning point, on
/// the first half period (0 ≤ τ ≤ π/r) \[-\].
pub fn den_hartog_displacement(
    frequency_ratio: f64,
    friction_ratio: f64,
    solution: &DenHartog,
    tau: f64,
) -> f64 {
    let r = frequency_ratio;
    let mu = friction_ratio;
    let v = 1.0 / (1.0 - r * r);
    let (s, c) = (PI / r).sin_cos();
    let u = s / (r * (1.0 + c));
    mu * tau.cos() + r * mu * u * tau.sin() + v * (r * tau + solution.turning_phase).cos() - mu
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn issue_values() {
        let a = den_hartog(0.5, 0.2).expect("valid").expect("non-stop");
        assert!((a.amplitude_ratio - 4.0 / 3.0).abs() < 1e-12);
        let b = den_hartog(1.5, 0.5).expect("valid").expect("non-stop");
        assert!((b.amplitude_ratio - 0.553_77).abs() < 5e-6);
    }

    #[test]
    fn solution_satisfies_the_matching_conditions() {
        for &(r, mu) in &[(0.8, 0.3), (1.5, 0.5), (2.5, 0.2), (0.5, 0.2)] {
            let d = den_hartog(r, mu).expect("valid").expect("non-stop");
            let x0 = den_hartog_displacement(r, mu, &d, 0.0);
            let x1 = den_hartog_displacement(r, mu, &d, PI / r);
            assert!(
                (x0 + d.amplitude_ratio).abs() < 1e-12,
                "x(0) = −X at r = {r}"
            );
            assert!(
                (x1 - d.amplitude_ratio).abs() < 1e-12,
                "x(π/ω) = X at r = {r}"
            );
            // The equation of motion with friction −F on the half period, by finite differences.
            let h = 1e-4;
            for &tau in &[0.3, 1.0, 0.9 * PI / r] {
                let xm = den_hartog_displacement(r, mu, &d, tau - h);
                let x = den_hartog_displacement(r, mu, &d, tau);
                let xp = den_hartog_displacement(r, mu, &d, tau + h);
                let acc = (xp - 2.0 * x + xm) / (h * h);
                let force = (r * tau + d.turning_phase).cos();
                assert!((acc + x + mu - force).abs() < 1e-6, "r = {r}, τ = {tau}");
            }
        }
    }

    #[test]
    fn no_friction_is_the_linear_response() {
        let d = den_hartog(2.0, 0.0).expect("valid").expect("motion");
        assert!((d.amplitude_ratio - 1.0 / 3.0).abs() < 1e-14);
        assert!((d.phase_lag - PI).abs() < 1e-14);
    }

    #[test]
    fn stops_and_bad_input() {
        // Low frequency with much friction: the mass stops at the ends of its stroke.
        assert_eq!(den_hartog(0.3, 0.6).expect("valid"), None);
        assert_eq!(
            den_hartog(2.5, 0.6).expect("valid"),
            None,
            "no break-away at the turning point"
        );
        assert_eq!(den_hartog(1.0, 0.2).expect("valid"), None);
        assert!(den_hartog(-1.0, 0.2).is_err());
        assert!(den_hartog(1.5, -0.1).is_err());
        assert!(den_hartog(f64::NAN, 0.1).is_err());
    }
}
