//! Equivalent linear gains of the friction elements (quasi-linearisation).
//!
//! The report's linear and quasi-linear analyses replace each friction surface by an equivalent
//! viscous damper (Law & Cooperrider 1981, ch. 2, "Coulomb Friction" and "Linear Analysis").
//!
//! * **Harmonic (describing function).** For a sinusoidal relative motion x = X·sin(ωt), the
//!   first-harmonic Coulomb force −F·sgn(ẋ) equals −c·ẋ with c = 4F/(πωX) \[N·s/m\] (equal energy
//!   per cycle, 4FX). For the linear viscous band of half-width v_b and a velocity amplitude
//!   V = ωX > v_b, the saturation describing function gives
//!   c = (2F/(πv_b))·(asin ρ + ρ·√(1 − ρ²)), ρ = v_b/V (and c = F/v_b for V ≤ v_b).
//! * **Spring in series with a slider.** With yield deflection x_y = F/k_s and amplitude
//!   X > x_y, the first-harmonic force is −(k′ + i·k″)·x with (Caughey, *J. Appl. Mech.* 27, 1960,
//!   for the elastic–perfectly-plastic element)
//!   k′ = (k_s/π)·(θ − ½·sin 2θ), cos θ = 1 − 2x_y/X, θ ∈ (0, π], and
//!   k″ = 4F·(X − x_y)/(πX²) (so the loss per cycle π·k″·X² = 4F·(X − x_y));
//!   for X ≤ x_y the element is the spring, k′ = k_s, k″ = 0.
//! * **Gaussian (statistical linearisation).** For a zero-mean Gaussian relative velocity of RMS
//!   σ_v, the mean-square-optimal gain of the Coulomb law is c = E\[v·F·sgn v\]/E\[v²\] =
//!   √(2/π)·F/σ_v \[N·s/m\] (Booton's method, as in the report's quasi-linear random response).

use super::{check_non_negative, check_positive};
use crate::error::Result;
use std::f64::consts::PI;

/// Equivalent viscous damping of Coulomb friction F \[N\] for a sinusoidal relative motion of
/// amplitude X \[m\] at angular frequency ω \[rad/s\]: c = 4F/(πωX) \[N·s/m\].
pub fn coulomb_harmonic_damping(force: f64, amplitude: f64, angular_frequency: f64) -> Result<f64> {
    let f = check_non_negative("breakout_force", force)?;
    let x = check_positive("amplitude", amplitude)?;
    let w = check_positive("angular_frequency", angular_frequency)?;
    Ok(4.0 * f / (PI * w * x))
}

/// Gaussian statistical-linearisation gain of Coulomb friction F \[N\] for a relative velocity of
/// RMS σ_v \[m/s\]: c = √(2/π)·F/σ_v \[N·s/m\].
pub fn coulomb_gaussian_damping(force: f64, velocity_rms: f64) -> Result<f64> {
    let f = check_non_negative("breakout_force", force)?;
    let s = check_positive("velocity_rms", velocity_rms)?;
    Ok((2.0 / PI).sqrt() * f / s)
}

/// Describing-function damping of the linear viscous band (force F \[N\], half-width v_b \[m/s\]) for a
/// sinusoidal relative velocity of amplitude V \[m/s\] \[N·s/m\].
pub fn viscous_band_harmonic_damping(
    force: f64,
    band_velocity: f64,
    velocity_amplitude: f64,
) -> Result<f64> {
    let f = check_non_negative("breakout_force", force)?;
    let vb = check_positive("band_velocity", band_velocity)?;
    let v = check_positive("velocity_amplitude", velocity_amplitude)?;
    let c0 = f / vb;
    if v <= vb {
        return Ok(c0);
    }
    let rho = vb / v;
    Ok(2.0 * c0 / PI * (rho.asin() + rho * (1.0 - rho * rho).sqrt()))
}

/// Equivalent complex stiffness k′ + i·k″ of a spring–slider element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexStiffness {
    /// In-phase part k′ \[N/m\].
    pub storage: f64,
    /// Quadrature (loss) part k″ \[N/m\]; the energy dissipated per cycle is π·k″·X².
    pub loss: f64,
}

/// Describing-function complex stiffness of a spring k_s \[N/m\] in series with a slider of force
/// F \[N\] for a sinusoidal relative displacement of amplitude X \[m\].
pub fn spring_slider_complex_stiffness(
    stiffness: f64,
    force: f64,
    amplitude: f64,
) -> Result<ComplexStiffness> {
    let k = check_positive("series_stiffness", stiffness)?;
    let f = check_non_negative("breakout_force", force)?;
    let x = check_positive("amplitude", amplitude)?;
    let xy = f / k;
    if x <= xy {
        return Ok(ComplexStiffness {
            storage: k,
            loss: 0.0,
        });
    }
    let theta = (1.0 - 2.0 * xy / x).clamp(-1.0, 1.0).acos();
    Ok(ComplexStiffness {
        storage: k / PI * (theta - 0.5 * (2.0 * theta).sin()),
        loss: 4.0 * f * (x - xy) / (PI * x * x),
    })
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are intended where the law is piecewise constant
mod tests {
    use super::*;
    use crate::elements::friction::{BreakOut, SpringSlider};

    /// First-harmonic Fourier coefficients of the force of a memoryless law over one cycle of
    /// x = X·sin(θ), by the midpoint rule with `n` points.
    fn harmonic<F: FnMut(f64, f64) -> f64>(amplitude: f64, n: usize, mut law: F) -> (f64, f64) {
        let (mut a, mut b) = (0.0, 0.0);
        for i in 0..n {
            let th = (i as f64 + 0.5) * 2.0 * PI / n as f64;
            let f = law(amplitude * th.sin(), amplitude * th.cos());
            a += f * th.sin();
            b += f * th.cos();
        }
        (a * 2.0 / n as f64, b * 2.0 / n as f64)
    }

    #[test]
    fn coulomb_gain_matches_fourier_coefficient() {
        let (f, x, w) = (30.0, 0.01, 5.0);
        let (_, b) = harmonic(x, 200_000, |_, xdot| -f * xdot.signum());
        let c = coulomb_harmonic_damping(f, x, w).expect("valid");
        // The quadrature term −c·ẋ has cos coefficient −c·ω·X.
        assert!((-b / (w * x) - c).abs() < 1e-6 * c);
    }

    #[test]
    fn gaussian_gain_matches_expectation() {
        // E|v| = σ·√(2/π) for a Gaussian; the gain is F·E|v|/σ².
        let c = coulomb_gaussian_damping(2.0, 0.5).expect("valid");
        assert!((c - 2.0 * (2.0 / PI).sqrt() / 0.5).abs() < 1e-15);
    }

    #[test]
    fn viscous_band_gain_limits_and_fourier() {
        let (f, vb) = (10.0, 0.2);
        assert_eq!(
            viscous_band_harmonic_damping(f, vb, 0.1).expect("valid"),
            50.0
        );
        let v = 1.0;
        let (_, b) = harmonic(v, 400_000, |_, xdot| -f * (xdot / vb).clamp(-1.0, 1.0));
        let c = viscous_band_harmonic_damping(f, vb, v).expect("valid");
        assert!((-b / v - c).abs() < 1e-6 * c);
        // Far outside the band it tends to the Coulomb gain 4F/(πV).
        let big = viscous_band_harmonic_damping(f, vb, 1e4).expect("valid");
        assert!((big - 4.0 * f / (PI * 1e4)).abs() < 1e-6 * big);
    }

    #[test]
    fn spring_slider_closed_form_matches_simulated_loop() {
        let (k, f) = (2.0e6, 5.0e3);
        for &x in &[0.002, 0.004, 0.01, 0.1] {
            // Start on the loop's lower branch and go round twice; keep the second cycle.
            let mut e =
                SpringSlider::new(k, BreakOut::constant(f).expect("valid"), 0.0).expect("valid");
            e.commit(-x, 0.0, 0.0);
            let n = 200_000;
            let (mut a, mut b) = (0.0, 0.0);
            for i in 0..(2 * n) {
                let th = -PI / 2.0 + (i as f64 + 0.5) * 2.0 * PI / n as f64;
                let xi = x * th.sin();
                e.commit(xi, 0.0, 0.0);
                let force = e.force(xi, 0.0, 0.0);
                if i >= n {
                    a += force * th.sin();
                    b += force * th.cos();
                }
            }
            let (a, b) = (a * 2.0 / n as f64, b * 2.0 / n as f64);
            let ks = spring_slider_complex_stiffness(k, f, x).expect("valid");
            // force ≈ −(k′·X·sin θ + k″·X·cos θ).
            assert!((-a / x - ks.storage).abs() < 1e-4 * k, "x = {x}");
            assert!((-b / x - ks.loss).abs() < 1e-4 * k, "x = {x}");
        }
        let elastic = spring_slider_complex_stiffness(k, f, 0.001).expect("valid");
        assert_eq!(
            elastic,
            ComplexStiffness {
                storage: k,
                loss: 0.0
            }
        );
    }

    #[test]
    fn gains_reject_bad_input() {
        assert!(coulomb_harmonic_damping(-1.0, 1.0, 1.0).is_err());
        assert!(coulomb_harmonic_damping(1.0, 0.0, 1.0).is_err());
        assert!(coulomb_gaussian_damping(1.0, f64::NAN).is_err());
        assert!(spring_slider_complex_stiffness(1.0, 1.0, -1.0).is_err());
    }
}
