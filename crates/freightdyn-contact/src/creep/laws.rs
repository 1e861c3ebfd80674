//! Creep-force laws for vehicle models: Kalker's linear theory with Shen–Hedrick–Elkins
//! saturation, and Polach's method.
//!
//! **Shen–Hedrick–Elkins** (Z. Y. Shen, J. K. Hedrick, J. A. Elkins, "A comparison of
//! alternative creep force models for rail vehicle dynamic analysis", *Proc. 8th IAVSD
//! Symposium*, 1983): the linear forces F′ = (Fx, Fy) of Kalker's theory (Fy including the
//! spin term) are scaled by ε = β/β′, β′ = |F′|, where β follows Johnson and Vermeulen's cubic
//!
//! ```text
//!   β = μN·[u − u²/3 + u³/27],  u = β′/(μN) ≤ 3;     β = μN,  u > 3
//! ```
//!
//! and the spin moment is scaled by the same ε.
//!
//! **Polach** (O. Polach, "A fast wheel–rail forces calculation computer code", *Vehicle System
//! Dynamics* 33 suppl. (1999) 728–739; with the reduction factors k_A, k_S of O. Polach, "Creep
//! forces in simulations of traction vehicles running on adhesion limit", *Wear* 258 (2005)
//! 992–1000). With s_x = ξ, s_y = η, s_ψ = φ·a, s = √(s_x² + s_y²):
//!
//! ```text
//!   C = (3/8)(G/a)·√((C11 s_x/s)² + (C22 s_y/s)²),   ε = (2/3)·C π a² b s/(μN)
//!   F = (2μN/π)·[k_A ε/(1 + (k_A ε)²) + arctan(k_S ε)],   F_x = F s_x/s,  F_y = F s_y/s
//! ```
//!
//! and the lateral force of spin, with X = 6.3(1 − e^{−a/b}),
//! s_c = s when |s_y + s_ψ| ≤ |s_y|, else √(s_x² + (s_y + s_ψ)²):
//!
//! ```text
//!   ε_M = (8/3)(G b √(ab)/(μN))·C23 s_c/(1 + X),   δ = (ε_M² − 1)/(ε_M² + 1)
//!   K_M = |ε_M|(δ³/3 − δ²/2 + 1/6) − (1/3)√((1 − δ²)³)
//!   F_yS = −(9/16)·μN·K_M·(1 + X)·s_ψ/s_c
//! ```
//!
//! We write F_yS with μN (not a·μN) so that it is a force; with it, F_yS → f23·φ at vanishing
//! spin (Kalker's linear term), which the tests check. Where F_x, F_y + F_yS together exceed
//! μN (large combined η and φ), we scale them back onto μN — our addition, so that the law
//! respects Coulomb's bound like the theories. Polach gives no spin moment; this law returns
//! Mz = 0. Forces act on the wheel and oppose the creepage (docs/conventions.md).

use super::{kalker_coefficients, CreepCoefficients, CreepForces, CreepMaterial, Creepage};
use crate::error::{finite, positive, ContactError, Result};
use std::f64::consts::PI;

fn check_load(normal_force: f64, friction: f64) -> Result<()> {
    positive("normal_force", normal_force)?;
    let mu = finite("friction", friction)?;
    if mu < 0.0 {
        return Err(ContactError::InvalidInput {
            name: "friction",
            value: mu,
            reason: "the coefficient of friction must be >= 0",
        });
    }
    Ok(())
}

fn check_creepage(c: &Creepage) -> Result<()> {
    c.check()
}

/// Linear creep forces (coefficients `f`) saturated by Shen, Hedrick and Elkins' use of the
/// Johnson–Vermeulen cubic; N \[N\] normal force, μ \[-\] friction.
///
/// # Errors
/// [`ContactError::InvalidInput`] for N ≤ 0, μ < 0 or non-finite creepages.
pub fn shen_hedrick_elkins(
    f: &CreepCoefficients,
    creepage: &Creepage,
    normal_force: f64,
    friction: f64,
) -> Result<CreepForces> {
    check_load(normal_force, friction)?;
    check_creepage(creepage)?;
    let lin = super::linear_forces(f, creepage);
    let beta_lin = lin.fx.hypot(lin.fy);
    if beta_lin == 0.0 {
        // No creep force to saturate; only a pure spin moment may remain (left linear).
        return Ok(lin);
    }
    let mun = friction * normal_force;
    let u = if mun > 0.0 {
        beta_lin / mun
    } else {
        f64::INFINITY
    };
    let beta = if u <= 3.0 {
        mun * (u - u * u / 3.0 + u * u * u / 27.0)
    } else {
        mun
    };
    let eps = beta / beta_lin;
    Ok(CreepForces {
        fx: eps * lin.fx,
        fy: eps * lin.fy,
        mz: eps * lin.mz,
    })
}

/// Parameters of Polach's method beyond the contact itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolachParams {
    /// Reduction factor in the area of adhesion k_A \[-\] (1 for the original 1999 method).
    pub k_a: f64,
    /// Reduction factor in the area of slip k_S \[-\] (1 for the original method).
    pub k_s: f64,
}

impl Default for PolachParams {
    fn default() -> Self {
        PolachParams { k_a: 1.0, k_s: 1.0 }
    }
}

/// Polach's creep forces for an ellipse a \[m\] (rolling direction) × b \[m\], normal force N \[N\],
/// friction μ \[-\], combined material and creepages; Mz = 0.
///
/// # Errors
/// [`ContactError::InvalidInput`] for non-positive a, b, N, G or k's, μ < 0, ν outside \[0, 0.5\]
/// or non-finite creepages.
pub fn polach(
    a: f64,
    b: f64,
    normal_force: f64,
    friction: f64,
    material: &CreepMaterial,
    creepage: &Creepage,
    params: &PolachParams,
) -> Result<CreepForces> {
    positive("a", a)?;
    positive("b", b)?;
    check_load(normal_force, friction)?;
    check_creepage(creepage)?;
    positive("k_a", params.k_a)?;
    positive("k_s", params.k_s)?;
    let k = kalker_coefficients(a / b, material.poisson_ratio)?;
    let g = material.shear_modulus;
    let mun = friction * normal_force;
    if mun == 0.0 {
        return Ok(CreepForces::default());
    }
    let (sx, sy, spsi) = (creepage.longitudinal, creepage.lateral, creepage.spin * a);
    let s = sx.hypot(sy);
    let (mut fx, mut fy) = (0.0, 0.0);
    if s > 0.0 {
        let c = 0.375 * (g / a) * (k.c11 * sx / s).hypot(k.c22 * sy / s);
        let eps = (2.0 / 3.0) * c * PI * a * a * b * s / mun;
        let ka = params.k_a * eps;
        let f = 2.0 * mun / PI * (ka / (1.0 + ka * ka) + (params.k_s * eps).atan());
        fx = f * sx / s;
        fy = f * sy / s;
    }
    if spsi != 0.0 {
        let sc = if (sy + spsi).abs() <= sy.abs() {
            s
        } else {
            sx.hypot(sy + spsi)
        };
        let x = 6.3 * (1.0 - (-a / b).exp());
        let em = (8.0 / 3.0) * (g * b * (a * b).sqrt() / mun) * k.c23 * sc / (1.0 + x);
        let d = (em * em - 1.0) / (em * em + 1.0);
        let km = em.abs() * (d * d * d / 3.0 - d * d / 2.0 + 1.0 / 6.0)
            - (1.0 - d * d).max(0.0).powf(1.5) / 3.0;
        fy += -(9.0 / 16.0) * mun * km * (1.0 + x) * spsi / sc;
    }
    // Adding the spin force to a saturated creep force can exceed Coulomb's limit (by up to
    // ~15 % of μN at combined large η and φ); we scale the resultant back onto μN there.
    let total = fx.hypot(fy);
    if total > mun {
        fx *= mun / total;
        fy *= mun / total;
    }
    Ok(CreepForces {
        fx: -fx,
        fy: -fy,
        mz: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::super::{creep_coefficients, linear_forces};
    use super::*;

    fn steel() -> CreepMaterial {
        CreepMaterial::equal(82e9, 0.28).unwrap()
    }

    fn cr(xi: f64, eta: f64, phi: f64) -> Creepage {
        Creepage {
            longitudinal: xi,
            lateral: eta,
            spin: phi,
        }
    }

    #[test]
    fn she_limits() {
        let f = creep_coefficients(0.006, 0.004, &steel(), 1.0).unwrap();
        let c = cr(1e-7, -2e-7, 1e-5);
        let lin = linear_forces(&f, &c);
        let s = shen_hedrick_elkins(&f, &c, 1e5, 0.3).unwrap();
        assert!((s.fx / lin.fx - 1.0).abs() < 1e-3);
        assert!((s.fy / lin.fy - 1.0).abs() < 1e-3);
        let big = shen_hedrick_elkins(&f, &cr(0.05, 0.02, 0.0), 1e5, 0.3).unwrap();
        assert!((big.fx.hypot(big.fy) - 3e4).abs() < 1e-6);
        // The cubic reaches μN exactly at u = 3 with zero slope: continuous saturation.
        let u3 = 3.0 * 3e4 / f.f11;
        let at = shen_hedrick_elkins(&f, &cr(u3, 0.0, 0.0), 1e5, 0.3).unwrap();
        assert!((at.fx + 3e4).abs() < 1e-6);
    }

    #[test]
    fn polach_limits() {
        let m = steel();
        let p = PolachParams::default();
        let f = creep_coefficients(0.006, 0.004, &m, 1.0).unwrap();
        for c in [cr(1e-7, 0.0, 0.0), cr(0.0, 1e-7, 0.0), cr(0.0, 0.0, 1e-5)] {
            let lin = linear_forces(&f, &c);
            let q = polach(0.006, 0.004, 1e5, 0.3, &m, &c, &p).unwrap();
            let scale = lin.fx.abs() + lin.fy.abs();
            assert!((q.fx - lin.fx).abs() < 1e-3 * scale, "{q:?} {lin:?}");
            assert!((q.fy - lin.fy).abs() < 1e-3 * scale, "{q:?} {lin:?}");
        }
        let q = polach(0.006, 0.004, 1e5, 0.3, &m, &cr(1.0, -1.0, 0.0), &p).unwrap();
        assert!((q.fx.hypot(q.fy) / 3e4 - 1.0).abs() < 1e-3);
        assert!(q.fx < 0.0 && q.fy > 0.0);
    }

    #[test]
    fn bad_input() {
        let m = steel();
        let p = PolachParams::default();
        assert!(polach(0.006, 0.004, -1.0, 0.3, &m, &cr(0.0, 0.0, 0.0), &p).is_err());
        let f = creep_coefficients(0.006, 0.004, &m, 1.0).unwrap();
        assert!(shen_hedrick_elkins(&f, &cr(f64::NAN, 0.0, 0.0), 1e5, 0.3).is_err());
    }
}
