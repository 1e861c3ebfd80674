//! Influence coefficients of the elastic half-space for uniform traction on rectangular
//! elements (Boussinesq–Cerruti).
//!
//! A point force on the surface of a half-space with shear modulus G and Poisson's ratio ν
//! displaces the surface point at (x, y) relative to it, ρ = √(x² + y²), by (K. L. Johnson,
//! *Contact Mechanics*, 1985, eqs. 3.19 and 3.86)
//!
//! ```text
//!   normal force P:       u_z = P(1 − ν)/(2πGρ)
//!   tangential force Q_x: u_x = Q_x/(2πG)·[(1 − ν)/ρ + ν x²/ρ³],   u_y = Q_x/(2πG)·ν x y/ρ³
//! ```
//!
//! For two bodies loaded by equal and opposite tractions the relative displacement doubles the
//! single-body value with the combined constants (2/G = 1/G₁ + 1/G₂, ν/G = (ν₁/G₁ + ν₂/G₂)/2):
//! factor 1/(πG). The normal–tangential coupling cancels for quasi-identical bodies and is
//! proportional to Kalker's difference parameter K = (G/4)((1 − 2ν₁)/G₁ − (1 − 2ν₂)/G₂)
//! otherwise. A normal point force P draws the surface of each body towards it,
//! u_r = −(1 − 2ν)P/(4πGρ) (Johnson eq. 3.19a at z = 0), so the displacement of body 1
//! relative to body 2 is
//!
//! ```text
//!   u_x = −(K/(πG))·P·x/ρ²,   u_y = −(K/(πG))·P·y/ρ²,
//! ```
//!
//! and by Betti's reciprocal theorem a tangential force Q on body 1 (−Q on body 2) separates
//! the surfaces by u_n = +(K/(πG))·(Q_x x + Q_y y)/ρ² (Cerruti: the surface ahead of a
//! tangential force sinks into the body, Johnson eq. 3.86c). x, y: field point minus source
//! point; u_n: the separation, positive in the direction of the pressure on body 1.
//!
//! Integrating over a rectangle \[x₁, x₂\] × \[y₁, y₂\] of the offset from the element uses the
//! antiderivatives (∂²F/∂x∂y = f)
//!
//! ```text
//!   f = 1/ρ:     F = x ln(y + ρ) + y ln(x + ρ)
//!   f = x²/ρ³:   F = y ln(x + ρ)
//!   f = y²/ρ³:   F = x ln(y + ρ)
//!   f = xy/ρ³:   F = −ρ
//!   f = x/ρ²:    F = y ln ρ + x atan(y/x)
//!   f = y/ρ²:    F = x ln ρ + y atan(x/y)
//! ```
//!
//! evaluated at the four corners, F(x₂,y₂) − F(x₁,y₂) − F(x₂,y₁) + F(x₁,y₁). The first is
//! Love's (1929) classical result for uniform pressure on a rectangle.

/// ln(y + ρ) with ρ = √(x² + y²), without cancellation for y < 0.
fn ln_y_plus_rho(x: f64, y: f64, rho: f64) -> f64 {
    if y >= 0.0 {
        (y + rho).ln()
    } else {
        (x * x / (rho - y)).ln()
    }
}

/// x·ln(y + ρ), with the limit 0 at x = 0.
fn x_ln(x: f64, y: f64, rho: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x * ln_y_plus_rho(x, y, rho)
    }
}

/// The corner functions (F₁, F_xx, F_yy, F_xy, F_x, F_y) at (x, y).
fn corner(x: f64, y: f64) -> [f64; 6] {
    let rho = x.hypot(y);
    if rho == 0.0 {
        return [0.0; 6];
    }
    let fyy = x_ln(x, y, rho);
    let fxx = x_ln(y, x, rho);
    // ∫∫ x/ρ² dx dy = y ln ρ + x atan(y/x): ∂/∂y gives ln ρ + 1, then ∂/∂x gives x/ρ².
    let fx = if x == 0.0 {
        y * rho.ln()
    } else {
        y * rho.ln() + x * (y / x).atan()
    };
    let fy = if y == 0.0 {
        x * rho.ln()
    } else {
        x * rho.ln() + y * (x / y).atan()
    };
    [fxx + fyy, fxx, fyy, -rho, fx, fy]
}

/// Integrals over one rectangular element of 1/ρ, x²/ρ³, y²/ρ³, xy/ρ³, x/ρ² and y/ρ², for the
/// field point at offset (x, y) from the element centre; the element has half-sizes (hx, hy).
pub fn element_integrals(x: f64, y: f64, hx: f64, hy: f64) -> [f64; 6] {
    let (x1, x2, y1, y2) = (x - hx, x + hx, y - hy, y + hy);
    let a = corner(x2, y2);
    let b = corner(x1, y2);
    let c = corner(x2, y1);
    let d = corner(x1, y1);
    let mut out = [0.0; 6];
    for k in 0..6 {
        out[k] = a[k] - b[k] - c[k] + d[k];
    }
    out
}

/// As [`element_integrals`] without the x/ρ² and y/ρ² integrals (returned as 0), for K = 0.
fn element_integrals_no_coupling(x: f64, y: f64, hx: f64, hy: f64) -> [f64; 6] {
    let (x1, x2, y1, y2) = (x - hx, x + hx, y - hy, y + hy);
    let f = |x: f64, y: f64| {
        let rho = x.hypot(y);
        if rho == 0.0 {
            return [0.0; 4];
        }
        let fyy = x_ln(x, y, rho);
        let fxx = x_ln(y, x, rho);
        [fxx + fyy, fxx, fyy, -rho]
    };
    let (a, b, c, d) = (f(x2, y2), f(x1, y2), f(x2, y1), f(x1, y1));
    let mut out = [0.0; 6];
    for k in 0..4 {
        out[k] = a[k] - b[k] - c[k] + d[k];
    }
    out
}

/// Influence coefficients on a regular grid, stored per offset (Toeplitz structure).
#[derive(Debug, Clone, Default)]
pub struct Influence {
    /// Elements in x (rolling direction).
    pub nx: usize,
    /// Elements in y.
    pub ny: usize,
    /// Normal displacement per unit pressure \[m/Pa\], index `offset(di, dj)`.
    pub nn: Vec<f64>,
    /// u_x per unit p_x \[m/Pa\].
    pub xx: Vec<f64>,
    /// u_y per unit p_y \[m/Pa\].
    pub yy: Vec<f64>,
    /// u_x per unit p_y (= u_y per unit p_x) \[m/Pa\].
    pub xy: Vec<f64>,
    /// Coupling: u_x per unit p_n, −(K/(πG))∫x/ρ² \[m/Pa\]; zero when K = 0. The separation
    /// per unit p_x is its transpose, −`xn` at the offset (di, dj) (Betti).
    pub xn: Vec<f64>,
    /// Coupling: u_y per unit p_n, −(K/(πG))∫y/ρ² \[m/Pa\]; the separation per unit p_y is −`yn`.
    pub yn: Vec<f64>,
}

impl Influence {
    /// Coefficients for elements dx × dy \[m\] (x decreasing with the index i, as in our grids:
    /// field minus source offset is (−(iₜ − iₛ)dx, (jₜ − jₛ)dy)), combined G \[Pa\], ν \[-\] and
    /// Kalker's difference parameter K \[-\].
    pub fn new(nx: usize, ny: usize, dx: f64, dy: f64, g: f64, nu: f64, k: f64) -> Self {
        let mut s = Influence::default();
        s.rebuild(nx, ny, dx, dy, g, nu, k);
        s
    }

    /// Recompute the coefficients in place for new arguments (as [`Influence::new`]); no
    /// allocation when the grid is not larger than before.
    #[allow(clippy::too_many_arguments)]
    pub fn rebuild(&mut self, nx: usize, ny: usize, dx: f64, dy: f64, g: f64, nu: f64, k: f64) {
        let w = (2 * nx - 1) * (2 * ny - 1);
        self.nx = nx;
        self.ny = ny;
        for v in [
            &mut self.nn,
            &mut self.xx,
            &mut self.yy,
            &mut self.xy,
            &mut self.xn,
            &mut self.yn,
        ] {
            v.clear();
            v.resize(w, 0.0);
        }
        let s = self;
        let c = 1.0 / (std::f64::consts::PI * g);
        for dj in -(ny as isize - 1)..=(ny as isize - 1) {
            for di in -(nx as isize - 1)..=(nx as isize - 1) {
                let x = -(di as f64) * dx;
                let y = dj as f64 * dy;
                let [i1, ixx, iyy, ixy, ix, iy] = if k == 0.0 {
                    element_integrals_no_coupling(x, y, 0.5 * dx, 0.5 * dy)
                } else {
                    element_integrals(x, y, 0.5 * dx, 0.5 * dy)
                };
                let o = s.offset(di, dj);
                s.nn[o] = c * (1.0 - nu) * i1;
                s.xx[o] = c * ((1.0 - nu) * i1 + nu * ixx);
                s.yy[o] = c * ((1.0 - nu) * i1 + nu * iyy);
                s.xy[o] = c * nu * ixy;
                s.xn[o] = -c * k * ix;
                s.yn[o] = -c * k * iy;
            }
        }
    }

    /// Index of the offset (di, dj) = (iₜ − iₛ, jₜ − jₛ).
    #[inline(always)]
    pub fn offset(&self, di: isize, dj: isize) -> usize {
        let w = 2 * self.nx - 1;
        ((dj + self.ny as isize - 1) as usize) * w + (di + self.nx as isize - 1) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force midpoint quadrature of the five integrands over the element.
    fn quadrature(x: f64, y: f64, hx: f64, hy: f64, n: usize) -> [f64; 6] {
        let mut out = [0.0; 6];
        let (sx, sy) = (2.0 * hx / n as f64, 2.0 * hy / n as f64);
        for i in 0..n {
            for j in 0..n {
                let u = x - hx + (i as f64 + 0.5) * sx;
                let v = y - hy + (j as f64 + 0.5) * sy;
                let r = u.hypot(v);
                let w = sx * sy;
                out[0] += w / r;
                out[1] += w * u * u / r.powi(3);
                out[2] += w * v * v / r.powi(3);
                out[3] += w * u * v / r.powi(3);
                out[4] += w * u / (r * r);
                out[5] += w * v / (r * r);
            }
        }
        out
    }

    #[test]
    fn closed_forms_match_quadrature() {
        for (x, y) in [
            (3.0, 2.0),
            (-2.5, 1.5),
            (1.5, -3.0),
            (-4.0, -0.0),
            (0.0, 5.0),
        ] {
            let exact = element_integrals(x, y, 0.5, 0.7);
            let num = quadrature(x, y, 0.5, 0.7, 400);
            for k in 0..6 {
                assert!(
                    (exact[k] - num[k]).abs() < 1e-5 * (1.0 + num[k].abs()),
                    "{x} {y} {k} {exact:?} {num:?}"
                );
            }
        }
    }

    #[test]
    fn self_influence_of_a_square_is_loves_value() {
        // Centre of a uniformly loaded square of side 2h: ∫∫ 1/ρ = 8h·ln(1 + √2) (Love 1929).
        let v = element_integrals(0.0, 0.0, 1.0, 1.0)[0];
        assert!((v - 8.0 * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-12);
    }
}
