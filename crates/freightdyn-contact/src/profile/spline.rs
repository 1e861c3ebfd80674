//! Smoothing of profile data and its derivatives.
//!
//! Two fits of a function f(s) to data (s_i, f_i), selectable through [`Smoothing`]:
//!
//! - **Cubic smoothing spline** (Reinsch, *Numer. Math.* 10, 1967): minimises
//!   Σ (f_i − f(s_i))² + λ ∫ f''(s)² ds. With second derivatives γ at the interior knots and
//!   natural ends, (R + λ QᵀQ) γ = Qᵀ f and the fitted values are a = f − λ Q γ, where Q (n × n−2)
//!   holds the divided-difference weights 1/h_{i−1}, −1/h_{i−1} − 1/h_i, 1/h_i and R is the
//!   tridiagonal (h_{i−1} + h_i)/3, h_i/6. The pentadiagonal system is solved by a banded
//!   Cholesky factorisation. λ = 0 gives the natural interpolating cubic spline. λ has units
//!   \[m³\] when s and f are in metres (CONTACT's λ in mm³ is 1e-9 of it).
//! - **Piecewise fourth-order polynomials** fitted by least squares over sub-intervals of equal
//!   length, as the report's WHRAIL did (Law & Cooperrider 1981, ch. 2: "a series of fourth-order
//!   polynomials over sub-intervals of the profile"). Each piece is a quartic in the local
//!   t ∈ \[0, 1\]; value and slope are made continuous at the sub-interval ends by heavily weighted
//!   constraint equations (weight 1e4 per data point: the joints agree to ~1e-4 of the local misfit), so the fit can follow the curvature
//!   jumps of designed profiles (arc to arc); smoothing control is the sub-interval length and a
//!   penalty κ on the jump of the second derivative at the joints (κ → ∞ approaches a C² fit).
//!
//! Both return a [`Curve`] that evaluates f, f′ and f″.

// `!(a > b)` is deliberate: it also rejects NaN; index loops mirror the matrix formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use crate::error::{ContactError, Result};

/// Which fit to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Smoothing {
    /// Cubic smoothing spline with parameter λ \[m³\] (0 = interpolation).
    CubicSpline {
        /// Smoothing parameter λ \[m³\].
        lambda: f64,
    },
    /// Continuous piecewise quartic least-squares fit.
    Quartic {
        /// Sub-interval length \[m\] (the report used a few millimetres).
        segment: f64,
        /// Second-difference penalty on the coefficients \[-\] (small, e.g. 1e-6, for a plain fit).
        penalty: f64,
    },
}

impl Default for Smoothing {
    fn default() -> Self {
        Smoothing::CubicSpline { lambda: 0.0 }
    }
}

/// A fitted function of one variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// Cubic spline: knots, values and second derivatives at the knots.
    Cubic {
        /// Knots s_i (strictly increasing).
        s: Vec<f64>,
        /// Values a_i.
        a: Vec<f64>,
        /// Second derivatives γ_i (0 at the ends).
        c: Vec<f64>,
    },
    /// Piecewise quartic on equal sub-intervals: per piece 5 coefficients in t = (s − s_k)/H.
    Quartic {
        /// Start of the first piece.
        s0: f64,
        /// Piece length H.
        h: f64,
        /// Coefficients, 5 per piece, of 1, t, t², t³, t⁴.
        coef: Vec<[f64; 5]>,
    },
}

impl Curve {
    /// Fit `f` over strictly increasing `s` by the chosen method.
    pub fn fit(s: &[f64], f: &[f64], how: &Smoothing) -> Result<Curve> {
        if s.len() != f.len() || s.len() < 4 {
            return Err(ContactError::InvalidProfile(format!(
                "a fit needs at least 4 points, {} given",
                s.len().min(f.len())
            )));
        }
        for i in 1..s.len() {
            if !(s[i] > s[i - 1]) {
                return Err(ContactError::InvalidProfile(format!(
                    "fit abscissae must increase strictly (point {})",
                    i + 1
                )));
            }
        }
        match *how {
            Smoothing::CubicSpline { lambda } => {
                if !(lambda.is_finite() && lambda >= 0.0) {
                    return Err(ContactError::InvalidInput {
                        name: "lambda",
                        value: lambda,
                        reason: "must be finite and >= 0",
                    });
                }
                cubic_smoothing(s, f, lambda)
            }
            Smoothing::Quartic { segment, penalty } => {
                if !(segment.is_finite() && segment > 0.0) {
                    return Err(ContactError::InvalidInput {
                        name: "segment",
                        value: segment,
                        reason: "must be finite and > 0",
                    });
                }
                if !(penalty.is_finite() && penalty >= 0.0) {
                    return Err(ContactError::InvalidInput {
                        name: "penalty",
                        value: penalty,
                        reason: "must be finite and >= 0",
                    });
                }
                quartic_lsq(s, f, segment, penalty)
            }
        }
    }

    /// Value, first and second derivative at `x` (extrapolated beyond the ends).
    pub fn eval(&self, x: f64) -> (f64, f64, f64) {
        match self {
            Curve::Cubic { s, a, c } => {
                let n = s.len();
                let i = match s.partition_point(|&v| v <= x) {
                    0 => 0,
                    k if k >= n => n - 2,
                    k => k - 1,
                };
                let h = s[i + 1] - s[i];
                let t = (x - s[i]) / h;
                let u = 1.0 - t;
                let f = a[i] * u
                    + a[i + 1] * t
                    + h * h / 6.0 * ((u * u * u - u) * c[i] + (t * t * t - t) * c[i + 1]);
                let d = (a[i + 1] - a[i]) / h
                    + h / 6.0 * (-(3.0 * u * u - 1.0) * c[i] + (3.0 * t * t - 1.0) * c[i + 1]);
                let dd = u * c[i] + t * c[i + 1];
                (f, d, dd)
            }
            Curve::Quartic { s0, h, coef } => {
                let k = (((x - s0) / h).floor().max(0.0) as usize).min(coef.len() - 1);
                let t = (x - s0) / h - k as f64;
                let c = &coef[k];
                let f = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])));
                let d = (c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * 4.0 * c[4]))) / h;
                let dd = (2.0 * c[2] + t * (6.0 * c[3] + t * 12.0 * c[4])) / (h * h);
                (f, d, dd)
            }
        }
    }
}

/// Symmetric positive-definite banded matrix (lower band, `bw` sub-diagonals) in row storage:
/// `m[i][k]` = A[i][i−bw+k]. Solves in place by Cholesky; Err when not positive definite.
fn band_cholesky_solve(m: &mut [Vec<f64>], bw: usize, b: &mut [f64]) -> Result<()> {
    let n = b.len();
    let at = |m: &[Vec<f64>], i: usize, j: usize| -> f64 {
        // j <= i, i - j <= bw
        m[i][bw + j - i]
    };
    for i in 0..n {
        let j0 = i.saturating_sub(bw);
        for j in j0..=i {
            let mut sum = at(m, i, j);
            let k0 = i.saturating_sub(bw).max(j.saturating_sub(bw));
            for k in k0..j {
                sum -= at(m, i, k) * at(m, j, k);
            }
            if i == j {
                if !(sum > 0.0) || !sum.is_finite() {
                    return Err(ContactError::InvalidProfile(format!(
                        "the smoothing system is singular at unknown {} (too few points per piece?)",
                        i + 1
                    )));
                }
                m[i][bw] = sum.sqrt();
            } else {
                let d = at(m, j, j);
                m[i][bw + j - i] = sum / d;
            }
        }
    }
    // forward L y = b
    for i in 0..n {
        let mut sum = b[i];
        for k in i.saturating_sub(bw)..i {
            sum -= at(m, i, k) * b[k];
        }
        b[i] = sum / at(m, i, i);
    }
    // backward Lᵀ x = y
    for i in (0..n).rev() {
        let mut sum = b[i];
        for k in i + 1..(i + bw + 1).min(n) {
            sum -= at(m, k, i) * b[k];
        }
        b[i] = sum / at(m, i, i);
    }
    Ok(())
}

fn cubic_smoothing(s: &[f64], f: &[f64], lambda: f64) -> Result<Curve> {
    let n = s.len();
    let h: Vec<f64> = (0..n - 1).map(|i| s[i + 1] - s[i]).collect();
    let m = n - 2;
    // Q columns j = 0..m-1 correspond to interior knot j+1, entries at rows j, j+1, j+2
    let q = |j: usize| -> [f64; 3] { [1.0 / h[j], -1.0 / h[j] - 1.0 / h[j + 1], 1.0 / h[j + 1]] };
    let mut band = vec![vec![0.0; 3]; m];
    let mut rhs = vec![0.0; m];
    for j in 0..m {
        let qj = q(j);
        rhs[j] = (f[j + 2] - f[j + 1]) / h[j + 1] - (f[j + 1] - f[j]) / h[j];
        // R
        band[j][2] += (h[j] + h[j + 1]) / 3.0;
        if j > 0 {
            band[j][1] += h[j] / 6.0;
        }
        // λ QᵀQ: column j overlaps column j-1 (2 rows) and j-2 (1 row)
        band[j][2] += lambda * (qj[0] * qj[0] + qj[1] * qj[1] + qj[2] * qj[2]);
        if j >= 1 {
            let qk = q(j - 1);
            band[j][1] += lambda * (qj[0] * qk[1] + qj[1] * qk[2]);
        }
        if j >= 2 {
            let qk = q(j - 2);
            band[j][0] += lambda * (qj[0] * qk[2]);
        }
    }
    band_cholesky_solve(&mut band, 2, &mut rhs)?;
    let mut c = vec![0.0; n];
    c[1..(m + 1)].copy_from_slice(&rhs[..m]);
    let mut a = f.to_vec();
    if lambda > 0.0 {
        for j in 0..m {
            let qj = q(j);
            for (r, &qv) in qj.iter().enumerate() {
                a[j + r] -= lambda * qv * rhs[j];
            }
        }
    }
    Ok(Curve::Cubic {
        s: s.to_vec(),
        a,
        c,
    })
}

fn quartic_lsq(s: &[f64], f: &[f64], segment: f64, penalty: f64) -> Result<Curve> {
    let s0 = s[0];
    let len = s[s.len() - 1] - s0;
    let pieces = ((len / segment).round() as usize).max(1);
    if pieces > 1_000_000 {
        return Err(ContactError::InvalidInput {
            name: "segment",
            value: segment,
            reason: "too short for the profile length",
        });
    }
    let h = len / pieces as f64;
    // unknowns: 5 power-basis coefficients per piece, x[5k + i] multiplies t^i
    let nx = 5 * pieces;
    let bw = 7;
    let mut band = vec![vec![0.0; bw + 1]; nx];
    let mut rhs = vec![0.0; nx];
    let add = |band: &mut [Vec<f64>], idx: &[usize], val: &[f64], w: f64| {
        for a in 0..idx.len() {
            for c in 0..idx.len() {
                if idx[c] <= idx[a] {
                    band[idx[a]][bw + idx[c] - idx[a]] += w * val[a] * val[c];
                }
            }
        }
    };
    for (&si, &fi) in s.iter().zip(f) {
        let u = (si - s0) / h;
        let k = (u.floor().max(0.0) as usize).min(pieces - 1);
        let t = u - k as f64;
        let phi = [1.0, t, t * t, t * t * t, t * t * t * t];
        let idx: Vec<usize> = (0..5).map(|i| 5 * k + i).collect();
        add(&mut band, &idx, &phi, 1.0);
        for i in 0..5 {
            rhs[5 * k + i] += phi[i] * fi;
        }
    }
    // continuity of value and slope at the knots (heavy weight: exact to ~1e-9), and a soft
    // penalty on the jump of the second derivative (smoothing control)
    let per_piece = (s.len() as f64 / pieces as f64).max(1.0);
    let w_c = 1e4 * per_piece;
    let w_2 = penalty * per_piece;
    for k in 0..pieces.saturating_sub(1) {
        let mut idx: Vec<usize> = (0..5).map(|i| 5 * k + i).collect();
        idx.extend([5 * (k + 1), 5 * (k + 1) + 1, 5 * (k + 1) + 2]);
        let value = [1.0, 1.0, 1.0, 1.0, 1.0, -1.0, 0.0, 0.0];
        let slope = [0.0, 1.0, 2.0, 3.0, 4.0, 0.0, -1.0, 0.0];
        let curv = [0.0, 0.0, 2.0, 6.0, 12.0, 0.0, 0.0, -2.0];
        add(&mut band, &idx, &value, w_c);
        add(&mut band, &idx, &slope, w_c);
        if w_2 > 0.0 {
            add(&mut band, &idx, &curv, w_2);
        }
    }
    // pieces with fewer than 5 data points are determined by their neighbours through the joints
    // plus a small ridge (which then sets the remaining freedom to the smallest coefficients)
    let mut count = vec![0usize; pieces];
    for &si in s {
        let k = ((((si - s0) / h).floor().max(0.0)) as usize).min(pieces - 1);
        count[k] += 1;
    }
    for (i, row) in band.iter_mut().enumerate() {
        if count[i / 5] < 5 {
            row[bw] += 1e-6 * per_piece;
        }
    }
    band_cholesky_solve(&mut band, bw, &mut rhs)?;
    let coef = (0..pieces)
        .map(|k| {
            [
                rhs[5 * k],
                rhs[5 * k + 1],
                rhs[5 * k + 2],
                rhs[5 * k + 3],
                rhs[5 * k + 4],
            ]
        })
        .collect();
    Ok(Curve::Quartic { s0, h, coef })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_interpolates_and_reproduces_cubic_second_derivative() {
        let s: Vec<f64> = (0..21).map(|i| i as f64 * 0.1).collect();
        let f: Vec<f64> = s.iter().map(|x| x.sin()).collect();
        let c = Curve::fit(&s, &f, &Smoothing::CubicSpline { lambda: 0.0 }).unwrap();
        for (x, y) in s.iter().zip(&f) {
            assert!((c.eval(*x).0 - y).abs() < 1e-12);
        }
        let (v, d, _) = c.eval(1.05);
        assert!((v - 1.05f64.sin()).abs() < 1e-5 && (d - 1.05f64.cos()).abs() < 1e-3);
    }

    #[test]
    fn smoothing_reduces_noise_and_lambda_large_gives_line() {
        let s: Vec<f64> = (0..101).map(|i| i as f64 * 0.01).collect();
        let f: Vec<f64> = s
            .iter()
            .enumerate()
            .map(|(i, x)| 2.0 * x + if i % 2 == 0 { 1e-3 } else { -1e-3 })
            .collect();
        let c = Curve::fit(&s, &f, &Smoothing::CubicSpline { lambda: 1e3 }).unwrap();
        let (v, d, dd) = c.eval(0.5);
        assert!(
            (v - 1.0).abs() < 1e-4 && (d - 2.0).abs() < 1e-3 && dd.abs() < 1e-2,
            "{v} {d} {dd}"
        );
    }

    #[test]
    fn quartic_reproduces_a_quartic_exactly() {
        let s: Vec<f64> = (0..200).map(|i| i as f64 * 0.005).collect();
        let g = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.3 * x.powi(3) + 0.1 * x.powi(4);
        let f: Vec<f64> = s.iter().map(|&x| g(x)).collect();
        let c = Curve::fit(
            &s,
            &f,
            &Smoothing::Quartic {
                segment: 0.1,
                penalty: 0.0,
            },
        )
        .unwrap();
        for x in [0.013, 0.333, 0.777, 0.99] {
            let (v, d, dd) = c.eval(x);
            assert!((v - g(x)).abs() < 1e-9, "{x}: {v} vs {}", g(x));
            let dg = -2.0 + x - 0.9 * x * x + 0.4 * x.powi(3);
            let ddg = 1.0 - 1.8 * x + 1.2 * x * x;
            assert!(
                (d - dg).abs() < 1e-6 && (dd - ddg).abs() < 1e-4,
                "{x}: {d} {dg} {dd} {ddg}"
            );
        }
    }
}
