//! Kalker's creep coefficients computed by the exact theory.

#![allow(clippy::needless_range_loop)]

use super::*;

/// Kalker's coefficients computed by the exact theory at vanishing creepage (full adhesion),
/// as the 1981 report's creep-coefficient program did: three solves with one creepage each on
/// a grid of nearly square elements, nx = n·√(a/b) and ny = n/√(a/b) (at least 8), and
///
/// ```text
///   C11 = −Fx/(G c² ξ),  C22 = −Fy/(G c² η),  C23 = −Fy/(G c³ φ),  C33 = −Mz/(G c⁴ φ).
/// ```
///
/// Returns the coefficients and the grid (nx, ny) used. The discrete values converge to first
/// order in the element size; [`exact_kalker_coefficients_extrapolated`] removes that term.
///
/// # Errors
/// [`ContactError::InvalidInput`] for a/b ≤ 0, ν outside \[0, 0.5\] or n < 8;
/// [`ContactError::Convergence`] from the solver.
pub fn exact_kalker_coefficients(
    a_over_b: f64,
    poisson_ratio: f64,
    n: usize,
) -> Result<(super::super::KalkerCoefficients, [usize; 2])> {
    positive("a_over_b", a_over_b)?;
    if n < 8 {
        return Err(ContactError::InvalidInput {
            name: "n",
            value: n as f64,
            reason: "use at least 8 elements across the contact",
        });
    }
    let material = CreepMaterial::equal(1.0e9, poisson_ratio)?;
    let c = 1.0e-3;
    let a = c * a_over_b.sqrt();
    let b = c / a_over_b.sqrt();
    let root = a_over_b.sqrt();
    let nx = ((n as f64 * root).round() as usize).max(8);
    let ny = ((n as f64 / root).round() as usize).max(8);
    let solve = |xi: f64, eta: f64, phi: f64| -> Result<ExactResult> {
        let mut i = ExactInput::new(
            a,
            b,
            1.0,
            1.0e12,
            material,
            Creepage {
                longitudinal: xi,
                lateral: eta,
                spin: phi,
            },
        );
        i.nx = nx;
        i.ny = ny;
        i.tolerance = 1e-9;
        exact(&i)
    };
    let eps = 1e-6;
    let g = material.shear_modulus;
    let fx = solve(eps, 0.0, 0.0)?;
    let fy = solve(0.0, eps, 0.0)?;
    let sp = solve(0.0, 0.0, eps / c)?;
    Ok((
        super::super::KalkerCoefficients {
            c11: -fx.totals.fx / (g * c * c * eps),
            c22: -fy.totals.fy / (g * c * c * eps),
            c23: -sp.totals.fy / (g * c * c * eps),
            c33: -sp.totals.mz / (g * c * c * c * eps),
        },
        [nx, ny],
    ))
}

/// [`exact_kalker_coefficients`] on grids n and 2n combined as 2·C(2n) − C(n) (Richardson
/// extrapolation for the first-order discretisation error). Returns the extrapolated values
/// and the finer grid.
///
/// # Errors
/// As [`exact_kalker_coefficients`].
pub fn exact_kalker_coefficients_extrapolated(
    a_over_b: f64,
    poisson_ratio: f64,
    n: usize,
) -> Result<(super::super::KalkerCoefficients, [usize; 2])> {
    let (c1, _) = exact_kalker_coefficients(a_over_b, poisson_ratio, n)?;
    let (c2, grid) = exact_kalker_coefficients(a_over_b, poisson_ratio, 2 * n)?;
    let ex = |x: f64, y: f64| 2.0 * y - x;
    Ok((
        super::super::KalkerCoefficients {
            c11: ex(c1.c11, c2.c11),
            c22: ex(c1.c22, c2.c22),
            c23: ex(c1.c23, c2.c23),
            c33: ex(c1.c33, c2.c33),
        },
        grid,
    ))
}
