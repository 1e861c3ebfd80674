//! A hysteretic closure of the Jenkins element for random response: Wen's equivalent
//! linearisation of a Bouc–Wen element (Y.-K. Wen, "Equivalent linearization for hysteretic
//! systems under random excitation", *J. Appl. Mech.* 47, 1980, 150–154).
//!
//! The Jenkins element (stick spring k_s \[N/m\] in series with a slider of break-out F \[N\],
//! yield deflection δ_y = F/k_s \[m\]) is represented by its force k_s·z on an internal
//! hysteretic coordinate z \[m\] that follows the deflection d \[m\]:
//!
//! ```text
//!   ż = A·ḋ − β·|ḋ|·|z|^(n−1)·z − γ·ḋ·|z|^n,   A = 1,  β = γ = 1/(2·δ_y^n),  n ≥ 1.
//! ```
//!
//! With these parameters |z| never exceeds δ_y (on loading, ż = ḋ·(1 − |z/δ_y|^n) vanishes at
//! |z| = δ_y: the force saturates at F), unloading is elastic with the stick stiffness exactly
//! (γ − β = 0), and as n → ∞ the loop tends to the elastic–perfectly-plastic Jenkins loop.
//!
//! Wen's linearisation replaces the rate law by ż = C_e·ḋ + K_e·z with the Gaussian
//! expectations C_e = E\[∂g/∂ḋ\], K_e = E\[∂g/∂z\] over the jointly Gaussian, zero-mean
//! (ḋ, z) (g the right-hand side; for Gaussian variables these are the mean-square-optimal
//! coefficients). Every term is homogeneous of degree n in (ḋ, z), so writing
//! ḋ = σ_ḋ·r·cos θ, z = σ_z·r·(ρ cos θ + √(1 − ρ²) sin θ) (ρ the correlation coefficient of ḋ
//! and z, r Rayleigh with E\[r^n\] = 2^(n/2)·Γ(1 + n/2), θ uniform) each expectation is E\[r^n\]
//! times a periodic integral over θ, computed by Gauss–Legendre quadrature on the panels between
//! the integrands' corners (where ḋ = 0 or z = 0). For n = 1 these are Wen's closed forms
//!
//! ```text
//!   C_e = A − √(2/π)·(β·E[ḋz]/σ_ḋ + γ·σ_z),   K_e = −√(2/π)·(β·σ_ḋ + γ·E[ḋz]/σ_z),
//! ```
//!
//! which the tests check the quadrature against. In the frequency domain the linearised element
//! is a frequency-dependent complex stiffness on its own coordinate,
//! F(ω) = k_s·C_e·jω/(jω − K_e)·d(ω): stuck (k_s·C_e) well above |K_e|, slipping (a damper
//! k_s·C_e/|K_e|) well below it.

use super::check_positive;
use crate::analysis::modal::C64;
use crate::error::{CoreError, Result};
use std::f64::consts::PI;

/// A Bouc–Wen element standing for a Jenkins element (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen {
    /// Stick stiffness k_s \[N/m\] or \[N·m/rad\].
    pub stiffness: f64,
    /// Yield deflection δ_y = F/k_s \[m\] or \[rad\].
    pub yield_deflection: f64,
    /// Exponent n ≥ 1 \[-\].
    pub exponent: f64,
}

/// Wen's equivalent linear coefficients of a Bouc–Wen element: ż = C_e·ḋ + K_e·z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WenCoefficients {
    /// C_e \[-\].
    pub rate: f64,
    /// K_e \[1/s\] (≤ 0).
    pub hysteretic: f64,
}

/// Positive nodes and weights of the 10-point Gauss–Legendre rule on \[−1, 1\].
const GL10: [(f64, f64); 5] = [
    (0.148_874_338_981_631_2, 0.295_524_224_714_752_87),
    (0.433_395_394_129_247_2, 0.269_266_719_309_996_35),
    (0.679_409_568_299_024_4, 0.219_086_362_515_982_04),
    (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
];

impl BoucWen {
    /// The Bouc–Wen element of a Jenkins element of stick stiffness `stiffness` k_s \[N/m\],
    /// break-out `break_out` F \[N\] (> 0) and exponent `exponent` n (≥ 1): A = 1,
    /// β = γ = 1/(2·δ_y^n), δ_y = F/k_s.
    ///
    /// # Errors
    /// `InvalidInput` for a stiffness or break-out not finite and > 0, or an exponent not finite
    /// and ≥ 1.
    pub fn from_jenkins(stiffness: f64, break_out: f64, exponent: f64) -> Result<BoucWen> {
        let k = check_positive("stick_stiffness", stiffness)?;
        let f = check_positive("breakout_force", break_out)?;
        if !(exponent.is_finite() && exponent >= 1.0) {
            return Err(CoreError::InvalidInput {
                name: "bouc_wen_exponent",
                value: exponent,
                reason: "must be finite and >= 1 [-]",
            });
        }
        Ok(BoucWen {
            stiffness: k,
            yield_deflection: f / k,
            exponent,
        })
    }

    /// β = γ = 1/(2·δ_y^n) \[m^−n\].
    pub fn beta(&self) -> f64 {
        0.5 / self.yield_deflection.powf(self.exponent)
    }

    /// The rate law ż = g(ḋ, z) \[m/s\] at deflection rate `rate` \[m/s\] and hysteretic
    /// coordinate `z` \[m\].
    pub fn rate_law(&self, rate: f64, z: f64) -> f64 {
        let b = self.beta();
        let n = self.exponent;
        let az = z.abs();
        rate - b * rate.abs() * az.powf(n - 1.0) * z - b * rate * az.powf(n)
    }

    /// Wen's coefficients for a zero-mean jointly Gaussian deflection rate of RMS `rate_rms`
    /// σ_ḋ \[m/s\] and hysteretic coordinate of RMS `z_rms` σ_z \[m\] with correlation
    /// coefficient `correlation` ρ = E\[ḋz\]/(σ_ḋ·σ_z) \[-\] (clamped to \[−1, 1\]).
    ///
    /// # Errors
    /// `InvalidInput` for an RMS not finite and ≥ 0 or a non-finite correlation.
    pub fn wen_coefficients(
        &self,
        rate_rms: f64,
        z_rms: f64,
        correlation: f64,
    ) -> Result<WenCoefficients> {
        for (name, v) in [("rate_rms", rate_rms), ("z_rms", z_rms)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(CoreError::InvalidInput {
                    name,
                    value: v,
                    reason: "must be finite and >= 0",
                });
            }
        }
        if !correlation.is_finite() {
            return Err(CoreError::InvalidInput {
                name: "correlation",
                value: correlation,
                reason: "must be finite, in [-1, 1]",
            });
        }
        let n = self.exponent;
        let b = self.beta();
        let rho = correlation.clamp(-1.0, 1.0);
        let s = (1.0 - rho * rho).max(0.0).sqrt();
        // E[r^n] of the unit Rayleigh radius.
        let mn = 2f64.powf(0.5 * n) * libm::tgamma(1.0 + 0.5 * n);
        // The angular means of sgn(u)|w|^(n−1)w, |w|^n, |u||w|^(n−1), u|w|^(n−1)sgn(w) with
        // u = cos θ, w = ρ cos θ + s sin θ = cos(θ − φ).
        let phi = s.atan2(rho);
        let mut cuts = vec![0.5 * PI, 1.5 * PI];
        for c in [phi + 0.5 * PI, phi + 1.5 * PI] {
            cuts.push(c.rem_euclid(2.0 * PI));
        }
        cuts.push(0.0);
        cuts.push(2.0 * PI);
        cuts.sort_by(f64::total_cmp);
        let mut acc = [0.0f64; 4];
        for w in cuts.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            if hi - lo <= 0.0 {
                continue;
            }
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for &(x, wt) in &GL10 {
                for th in [mid - half * x, mid + half * x] {
                    let u = th.cos();
                    let ww = (th - phi).cos();
                    let aw = ww.abs();
                    let p1 = aw.powf(n - 1.0);
                    let f = [
                        u.signum() * p1 * ww,
                        p1 * aw,
                        u.abs() * p1,
                        u * p1 * ww.signum(),
                    ];
                    for (a, v) in acc.iter_mut().zip(f) {
                        *a += wt * half * v;
                    }
                }
            }
        }
        let [a1, a2, a3, a4] = acc.map(|a| a / (2.0 * PI));
        let zn = z_rms.powf(n);
        let zn1 = z_rms.powf(n - 1.0);
        Ok(WenCoefficients {
            rate: 1.0 - b * mn * zn * (a1 + a2),
            hysteretic: -n * b * mn * rate_rms * zn1 * (a3 + a4),
        })
    }

    /// The linearised element's force per unit deflection at angular frequency `omega` \[rad/s\]:
    /// k_s·C_e·jω/(jω − K_e) \[N/m\] (the hysteretic coordinate's gain z/d times k_s).
    pub fn complex_stiffness(&self, c: WenCoefficients, omega: f64) -> C64 {
        self.stiffness * hysteretic_gain(c, omega)
    }

    /// First-harmonic (storage, loss) stiffness \[N/m\] of the Bouc–Wen element for
    /// d = X·sin(ωt) with amplitude `amplitude` X \[m\] (rate-independent, so ω does not enter):
    /// the steady loop integrated by RK4 in the phase (`steps` per cycle, until two successive
    /// cycles agree to 1e-9·k_s), the first harmonic k_s·z ≈ k′·X·sin θ + k″·X·cos θ.
    ///
    /// # Errors
    /// `InvalidInput` for an amplitude not finite and > 0.
    pub fn sinusoidal_df(&self, amplitude: f64, steps: usize) -> Result<(f64, f64)> {
        let x = check_positive("amplitude", amplitude)?;
        let steps = steps.max(64);
        let h = 2.0 * PI / steps as f64;
        let f = |th: f64, z: f64| self.rate_law(x * th.cos(), z);
        let mut z = 0.0;
        let mut prev = (f64::NAN, f64::NAN);
        for _ in 0..200 {
            let (mut s, mut c) = (0.0, 0.0);
            for i in 0..steps {
                let th = i as f64 * h;
                // The trapezoidal sums of z·sin θ and z·cos θ over the cycle (periodic: exact
                // for the smooth loop up to the step's error).
                s += z * th.sin();
                c += z * th.cos();
                let k1 = f(th, z);
                let k2 = f(th + 0.5 * h, z + 0.5 * h * k1);
                let k3 = f(th + 0.5 * h, z + 0.5 * h * k2);
                let k4 = f(th + h, z + h * k3);
                z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
            let g = (
                self.stiffness * 2.0 * s / (steps as f64 * x),
                self.stiffness * 2.0 * c / (steps as f64 * x),
            );
            if (g.0 - prev.0).abs() < 1e-9 * self.stiffness
                && (g.1 - prev.1).abs() < 1e-9 * self.stiffness
            {
                return Ok(g);
            }
            prev = g;
        }
        Ok(prev)
    }
}

/// The hysteretic coordinate's gain z(ω)/d(ω) = C_e·jω/(jω − K_e) \[-\] at angular frequency
/// `omega` \[rad/s\].
pub fn hysteretic_gain(c: WenCoefficients, omega: f64) -> C64 {
    let jw = C64::new(0.0, omega);
    jw * c.rate / (jw - c.hysteretic)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::friction::describing::spring_slider_complex_stiffness;

    /// The quadrature against Wen's n = 1 closed forms (β = γ).
    #[test]
    fn n1_matches_wens_closed_forms() {
        let e = BoucWen::from_jenkins(2.0e6, 3.0e3, 1.0).unwrap();
        let b = e.beta();
        let k = (2.0 / PI).sqrt();
        for (sv, sz, rho) in [
            (0.01, 1e-3, 0.3),
            (0.2, 5e-4, -0.7),
            (1e-3, 2e-3, 0.0),
            (0.05, 1e-4, 0.999),
            (0.05, 1e-4, 1.0),
            (0.05, 1e-4, -1.0),
        ] {
            let c = e.wen_coefficients(sv, sz, rho).unwrap();
            let edz = rho * sv * sz;
            let ce = 1.0 - k * (b * edz / sv + b * sz);
            let ke = -k * (b * sv + b * edz / sz);
            assert!((c.rate - ce).abs() < 1e-12 * (1.0 + ce.abs()), "{c:?} {ce}");
            assert!(
                (c.hysteretic - ke).abs() < 1e-12 * (ke.abs() + b * sv),
                "{c:?} {ke}"
            );
        }
    }

    /// n = 2 against an independent 2-D Gauss–Hermite quadrature over (ḋ, z) (60 × 60 points:
    /// the integrands' corners limit it to about 1e-4).
    #[test]
    fn n2_matches_hermite_quadrature() {
        let e = BoucWen::from_jenkins(1.0, 1.0, 2.0).unwrap();
        let (sv, sz, rho) = (0.7, 0.6, 0.4);
        let c = e.wen_coefficients(sv, sz, rho).unwrap();
        // Probabilists' Gauss–Hermite nodes by the Golub–Welsch recurrence would need an
        // eigen-solver; use a fine midpoint rule on a truncated square instead.
        let m = 1200;
        let l = 8.0;
        let h = 2.0 * l / m as f64;
        let s = (1.0f64 - rho * rho).sqrt();
        let (mut ce, mut ke) = (0.0, 0.0);
        for i in 0..m {
            let u = -l + (i as f64 + 0.5) * h;
            for j in 0..m {
                let v = -l + (j as f64 + 0.5) * h;
                let w = (-(u * u + v * v) / 2.0).exp() / (2.0 * PI) * h * h;
                let dd = sv * u;
                let z = sz * (rho * u + s * v);
                let b = e.beta();
                ce += w * (1.0 - b * dd.signum() * z.abs() * z - b * z * z);
                ke += w * (-2.0 * b * dd.abs() * z.abs() - 2.0 * b * dd * z.abs() * z.signum());
            }
        }
        assert!((c.rate - ce).abs() < 1e-4, "{} vs {ce}", c.rate);
        assert!(
            (c.hysteretic - ke).abs() < 1e-4 * ke.abs(),
            "{} vs {ke}",
            c.hysteretic
        );
    }

    /// The sinusoidal loop: elastic at small amplitude, the Jenkins element's describing
    /// function within 0.1·k_s at every amplitude for n = 5 (worst at X = δ_y, where the Jenkins
    /// loop has its corner), and its large-amplitude limit.
    #[test]
    fn sinusoidal_loop_approaches_the_jenkins_describing_function() {
        let (ks, f) = (1.78e7, 4.45e3);
        let xy = f / ks;
        let mut worst = [0.0f64; 9];
        for (i, n) in [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 12.0, 16.0]
            .into_iter()
            .enumerate()
        {
            let e = BoucWen::from_jenkins(ks, f, n).unwrap();
            for r in [0.05, 0.3, 0.7, 0.9, 1.0, 1.1, 1.3, 2.0, 4.0, 10.0, 40.0] {
                let (kp, kq) = e.sinusoidal_df(r * xy, 4000).unwrap();
                let j = spring_slider_complex_stiffness(ks, f, r * xy).unwrap();
                let err = (kp - j.storage).abs().max((kq - j.loss).abs()) / ks;
                worst[i] = worst[i].max(err);
            }
        }
        // Measured: n = 1: 0.27, 2: 0.15, 3: 0.12, 4: 0.10, 5: 0.086, 8: 0.061, 16: 0.034.
        assert!(worst[4] < 0.1, "{worst:?}");
        assert!(worst[3] > 0.1 && worst[0] > 0.25, "{worst:?}");
        assert!(worst.windows(2).all(|w| w[1] < w[0]), "{worst:?}");
        // Far beyond yield both are the slider: k′ → 0, k″ → 4F/(πX).
        let e = BoucWen::from_jenkins(ks, f, 5.0).unwrap();
        let x = 200.0 * xy;
        let (kp, kq) = e.sinusoidal_df(x, 20000).unwrap();
        let j = spring_slider_complex_stiffness(ks, f, x).unwrap();
        assert!(
            kp < 1e-3 * ks && (kp - j.storage).abs() < 0.05 * j.storage,
            "{kp} {j:?}"
        );
        assert!(
            (kq - 4.0 * f / (PI * x)).abs() < 0.02 * 4.0 * f / (PI * x),
            "{kq}"
        );
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(BoucWen::from_jenkins(1.0, 1.0, 0.5).is_err());
        assert!(BoucWen::from_jenkins(1.0, 0.0, 2.0).is_err());
        let e = BoucWen::from_jenkins(1.0, 1.0, 2.0).unwrap();
        assert!(e.wen_coefficients(f64::NAN, 1.0, 0.0).is_err());
        assert!(e.wen_coefficients(1.0, 1.0, f64::INFINITY).is_err());
    }
}
