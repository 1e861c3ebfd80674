//! A profile prepared for the contact search: the part of the smoothed profile that is a function
//! z(y), tabulated on a uniform lateral grid with its slope and second derivative.
//!
//! 1. The **contact branch** of the raw points runs from the anchor (a rail's top, a wheel's
//!    flange tip) outwards on both sides while y keeps increasing away from it: the part of the
//!    surface that can be seen from the other body. Points that step back by less than
//!    [`NOISE_BACKTRACK`] behind the furthest point so far are skipped as measurement noise; a
//!    larger step back (an undercut, a folded side face) ends the branch.
//! 2. y(s) and z(s) are fitted over the chord-length parameter s of that run with the chosen
//!    [`Smoothing`] (so near-vertical parts are handled without infinite slopes).
//! 3. The smoothed curve is sampled densely; from the anchor outwards it is kept while dy/ds > 0
//!    and the surface is flatter than [`MAX_SLOPE_ANGLE`]; on that range z, dz/dy =
//!    z_s/y_s and d²z/dy² = (z_ss·y_s − z_s·y_ss)/y_s³ are tabulated every `step` in y.
//! 4. Between nodes z is the cubic Hermite interpolant of the nodal z and dz/dy (error O(step⁴)),
//!    d²z/dy² is interpolated linearly.

// `!(a > b)` is deliberate: it also rejects NaN; index loops mirror the matrix formulas; exact
// float comparisons here test for a stalled iteration or an exact table end.
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop,
    clippy::float_cmp
)]

use crate::error::{ContactError, Result};
use crate::profile::spline::{Curve, Smoothing};
use crate::profile::{Profile, ProfileKind};

/// Steepest surface kept for the contact search \[rad\] (85°); flange backs and rail side faces
/// beyond it cannot carry a contact in a quasi-static geometry table.
pub const MAX_SLOPE_ANGLE: f64 = 85.0 * std::f64::consts::PI / 180.0;

/// Largest step back in y \[m\] that the contact branch treats as measurement noise (1 mm; the
/// measured Car*.whl wheels have a 0.6 mm spike at the flange tip).
pub const NOISE_BACKTRACK: f64 = 1e-3;

/// Default lateral grid step of the tabulated profile \[m\] (0.05 mm).
pub const DEFAULT_STEP: f64 = 5e-5;

/// A profile tabulated as a function of y (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledProfile {
    /// Wheel or rail.
    pub kind: ProfileKind,
    /// First node \[m\].
    pub y0: f64,
    /// Node spacing \[m\].
    pub step: f64,
    /// z at the nodes \[m\].
    pub z: Vec<f64>,
    /// dz/dy at the nodes \[-\].
    pub dz: Vec<f64>,
    /// d²z/dy² at the nodes \[1/m\].
    pub ddz: Vec<f64>,
    /// 1 / step \[1/m\].
    inv_step: f64,
    /// z, dz·step, and the Hermite coefficients c2, c3 per interval (hot path of the search).
    cubic: Vec<[f64; 4]>,
}

impl SampledProfile {
    /// Prepare `profile` with the given smoothing and grid step \[m\].
    pub fn new(profile: &Profile, smoothing: &Smoothing, step: f64) -> Result<SampledProfile> {
        if !(step.is_finite() && (1e-6..=1e-3).contains(&step)) {
            return Err(ContactError::InvalidInput {
                name: "step",
                value: step,
                reason: "grid step must be between 1e-6 and 1e-3 m",
            });
        }
        let n = profile.len();
        let a = profile.anchor();
        // the contact branch: from the anchor outwards while y keeps its direction; points that
        // step back by less than NOISE_BACKTRACK behind the furthest point so far are measurement
        // noise (a spike at a measured flange tip) and are skipped, a larger step back ends it
        let py = &profile.y;
        let mut back: Vec<usize> = Vec::new();
        let mut edge = py[a];
        for i in (0..a).rev() {
            if py[i] < edge {
                back.push(i);
                edge = py[i];
            } else if py[i] - edge >= NOISE_BACKTRACK {
                break;
            }
        }
        let mut idx: Vec<usize> = back.into_iter().rev().collect();
        let pos_a = idx.len();
        idx.push(a);
        let mut edge = py[a];
        for i in a + 1..n {
            if py[i] > edge {
                idx.push(i);
                edge = py[i];
            } else if edge - py[i] >= NOISE_BACKTRACK {
                break;
            }
        }
        let name = &profile.name;
        if idx.len() < crate::profile::MIN_POINTS {
            return Err(ContactError::InvalidProfile(format!(
                "{} '{name}': only {} points around the {} form a function of y",
                profile.kind.name(),
                idx.len(),
                if profile.kind == ProfileKind::Rail {
                    "rail top"
                } else {
                    "flange tip"
                }
            )));
        }
        let ys: Vec<f64> = idx.iter().map(|&i| profile.y[i]).collect();
        let zs: Vec<f64> = idx.iter().map(|&i| profile.z[i]).collect();
        let (ys, zs) = (&ys[..], &zs[..]);
        let mut s = Vec::with_capacity(ys.len());
        s.push(0.0);
        for k in 1..ys.len() {
            let d = (ys[k] - ys[k - 1]).hypot(zs[k] - zs[k - 1]);
            s.push(s[k - 1] + d);
        }
        let cy = Curve::fit(&s, ys, smoothing)?;
        let cz = Curve::fit(&s, zs, smoothing)?;
        let total = s[s.len() - 1];
        let nd = ((total / (0.5 * step)).ceil() as usize).clamp(10, 5_000_000);
        let mut dense: Vec<[f64; 6]> = Vec::with_capacity(nd + 1);
        for k in 0..=nd {
            let sk = total * k as f64 / nd as f64;
            let (y, y1, y2) = cy.eval(sk);
            let (z, z1, z2) = cz.eval(sk);
            dense.push([y, z, y1, z1, y2, z2]);
        }
        let sa = s[pos_a];
        let ka = ((sa / total * nd as f64).round() as usize).min(nd);
        let ok = |d: &[f64; 6]| {
            d[2] > 0.0
                && d[3].abs() < d[2] * MAX_SLOPE_ANGLE.tan()
                && d.iter().all(|v| v.is_finite())
        };
        if !ok(&dense[ka]) {
            return Err(ContactError::InvalidProfile(format!(
                "{} '{name}': the smoothed profile is not a function of y at its {}",
                profile.kind.name(),
                if profile.kind == ProfileKind::Rail {
                    "top"
                } else {
                    "flange tip"
                }
            )));
        }
        let (mut k0, mut k1) = (ka, ka);
        while k0 > 0 && ok(&dense[k0 - 1]) && dense[k0 - 1][0] < dense[k0][0] {
            k0 -= 1;
        }
        while k1 < nd && ok(&dense[k1 + 1]) && dense[k1 + 1][0] > dense[k1][0] {
            k1 += 1;
        }
        let ya = dense[k0][0];
        let yb = dense[k1][0];
        let nodes = ((yb - ya) / step).floor() as usize;
        if nodes < 8 {
            return Err(ContactError::InvalidProfile(format!(
                "{} '{name}': the usable part is only {:.3} mm wide",
                profile.kind.name(),
                (yb - ya) * 1e3
            )));
        }
        let mut z = Vec::with_capacity(nodes + 1);
        let mut dz = Vec::with_capacity(nodes + 1);
        let mut ddz = Vec::with_capacity(nodes + 1);
        let mut j = k0;
        for i in 0..=nodes {
            let yt = ya + step * i as f64;
            while j + 1 < k1 && dense[j + 1][0] <= yt {
                j += 1;
            }
            let (p, q) = (&dense[j], &dense[(j + 1).min(k1)]);
            let frac = if q[0] > p[0] {
                ((yt - p[0]) / (q[0] - p[0])).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut sk = total * (j as f64 + frac) / nd as f64;
            for _ in 0..3 {
                let (y, y1, _) = cy.eval(sk);
                if y1 > 0.0 {
                    sk -= (y - yt) / y1;
                }
            }
            let (_, y1, y2) = cy.eval(sk);
            let (zz, z1, z2) = cz.eval(sk);
            z.push(zz);
            dz.push(z1 / y1);
            ddz.push((z2 * y1 - z1 * y2) / (y1 * y1 * y1));
        }
        let cubic = (0..z.len() - 1)
            .map(|k| {
                let (z0, z1, d0, d1) = (z[k], z[k + 1], dz[k] * step, dz[k + 1] * step);
                [
                    z0,
                    d0,
                    3.0 * (z1 - z0) - 2.0 * d0 - d1,
                    2.0 * (z0 - z1) + d0 + d1,
                ]
            })
            .collect();
        Ok(SampledProfile {
            kind: profile.kind,
            y0: ya,
            step,
            z,
            dz,
            ddz,
            inv_step: 1.0 / step,
            cubic,
        })
    }

    /// Lateral range \[m\] covered by the table.
    pub fn range(&self) -> (f64, f64) {
        (self.y0, self.y0 + self.step * (self.z.len() - 1) as f64)
    }

    /// Node position \[m\].
    #[inline]
    pub fn node(&self, i: usize) -> f64 {
        self.y0 + self.step * i as f64
    }

    /// z at y (cubic Hermite), `None` outside the table; the hot path of the contact search.
    #[inline]
    pub fn eval_z(&self, y: f64) -> Option<f64> {
        let u = (y - self.y0) * self.inv_step;
        if u >= 0.0 {
            let k = u as usize;
            if let Some(c) = self.cubic.get(k) {
                let t = u - k as f64;
                return Some(c[0] + t * (c[1] + t * (c[2] + t * c[3])));
            }
            let last = self.z.len() - 1;
            if k == last && u == last as f64 {
                return Some(self.z[last]);
            }
        }
        None
    }

    /// z and dz/dy at y, `None` outside the table.
    #[inline]
    pub fn eval(&self, y: f64) -> Option<(f64, f64)> {
        let u = (y - self.y0) / self.step;
        if !(u >= 0.0) {
            return None;
        }
        let k = u as usize;
        let last = self.z.len() - 1;
        if k >= last {
            return if k == last && u <= last as f64 {
                Some((self.z[last], self.dz[last]))
            } else {
                None
            };
        }
        let t = u - k as f64;
        let h = self.step;
        let (z0, z1, d0, d1) = (self.z[k], self.z[k + 1], self.dz[k] * h, self.dz[k + 1] * h);
        let t2 = t * t;
        let t3 = t2 * t;
        let f = (2.0 * t3 - 3.0 * t2 + 1.0) * z0
            + (t3 - 2.0 * t2 + t) * d0
            + (-2.0 * t3 + 3.0 * t2) * z1
            + (t3 - t2) * d1;
        let df = ((6.0 * t2 - 6.0 * t) * z0
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (-6.0 * t2 + 6.0 * t) * z1
            + (3.0 * t2 - 2.0 * t) * d1)
            / h;
        Some((f, df))
    }

    /// d²z/dy² at y \[1/m\] (linear between nodes, clamped to the table).
    pub fn second_derivative(&self, y: f64) -> f64 {
        let u = ((y - self.y0) / self.step).clamp(0.0, (self.z.len() - 1) as f64);
        let k = (u as usize).min(self.z.len() - 2);
        let t = u - k as f64;
        self.ddz[k] * (1.0 - t) + self.ddz[k + 1] * t
    }

    /// Signed curvature of the surface across the profile at y \[1/m\], positive when convex as seen
    /// from the other body (Hertz convention): rail κ = z''/(1+z'²)^{3/2}, wheel κ = −z''/(1+z'²)^{3/2}.
    pub fn curvature(&self, y: f64) -> f64 {
        let d = self.eval(y).map(|v| v.1).unwrap_or(0.0);
        let k = self.second_derivative(y) / (1.0 + d * d).powf(1.5);
        match self.kind {
            ProfileKind::Rail => k,
            ProfileKind::Wheel => -k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wheel-like profile: a flange (tip at y = 0.015, z = 0.028) and a conical tread out to
    /// y = 0.13; `spike` moves the tip point forward in y by that much (a measurement spike that
    /// makes the next points step back).
    fn wheel(spike: f64) -> Profile {
        let (mut y, mut z) = (Vec::new(), Vec::new());
        for i in 0..=60 {
            let t = i as f64 / 60.0;
            y.push(0.015 * t);
            z.push(0.028 * (1.0 - (1.0 - t).powi(2)));
        }
        for i in 1..=230 {
            let v = 0.015 + 5e-4 * i as f64;
            y.push(v);
            z.push((0.028 - 50.0 * (v - 0.015).powi(2)).max(-0.025 * (v - 0.07)));
        }
        y[60] += spike;
        Profile::new(ProfileKind::Wheel, "w", y, z, None).unwrap()
    }

    #[test]
    fn small_backtracks_at_the_anchor_are_skipped_large_ones_end_the_branch() {
        let ok = SampledProfile::new(&wheel(0.0), &Smoothing::default(), DEFAULT_STEP).unwrap();
        assert!(ok.range().1 > 0.129);
        // 0.6 mm spike (as in the measured Car7216 wheel): the tread is still part of the branch
        let s = SampledProfile::new(&wheel(6e-4), &Smoothing::default(), DEFAULT_STEP).unwrap();
        assert!(s.range().1 > 0.129, "range {:?}", s.range());
        // a 2 mm step back is a fold: the branch ends at the tip and only the flange side is left
        let f = SampledProfile::new(&wheel(2e-3), &Smoothing::default(), DEFAULT_STEP).unwrap();
        assert!(f.range().1 < 0.0175, "range {:?}", f.range());
    }
}
