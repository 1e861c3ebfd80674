//! Elastic contact reference point for a wheel load: an option on top of the rigid search.
//!
//! The rigid table reports the point of minimum vertical gap. Under a wheel load the bodies
//! approach by a few hundredths of a millimetre and the contact patch covers the whole region
//! where the undeformed profiles would interpenetrate; where the gap is nearly conformal (S1002 on
//! UIC60 at 1:40 around y = 0: several minima within 10–40 µm) that patch is 8–16 mm wide and its
//! centre is not any rigid contact point. Mature tools report a *contact reference point* of the
//! patch instead; this module computes one the way CONTACT defines it (E.A.H. Vollebregt's
//! CONTACT, module 1 with its default discretisation "weighted centre, weighted angle" and default
//! gap weighting; the definition read from its Apache-2.0 source, `m_wr_locatecp.f90`):
//!
//! 1. **Approach.** For a trial vertical approach d of the wheel (beyond rigid touching) the
//!    vertical interpenetration is p(y) = d − (g(y) − g_min) on the wheel nodes, g the rigid
//!    vertical gap. Its connected regions are the candidate patches; regions whose lateral distance
//!    is below `patch_separation` (CONTACT's D_SEP, 8 mm in the benchmark) form one patch.
//!    Each patch's normal force is that of an *equivalent Hertz ellipse*: the longitudinal
//!    relative curvature A = cos δ/(2r) at its deepest point and the lateral one B chosen so that
//!    the quadratic gap A x² + B s² of the same depth has the same strip integral
//!    ∫ p_n(s)^{3/2} ds as the real patch (the integral a Winkler/strip model of the patch's
//!    force is proportional to): B = ((3π/8) p_max² / ∫ p_n^{3/2} ds)². For a Hertzian gap this is
//!    Hertz exactly; for a conformal gap the wide patch carries more at the same approach. The
//!    force at normal approach p_max follows from Hertz's N ∝ δ^{3/2} (Johnson, *Contact
//!    Mechanics*, 1985, §4.2). The approach d is the root of Σ N_k cos δ_k = Q (bracketing by
//!    doubling, then regula falsi on ln Q against ln d).
//! 2. **Reference point.** The weighted centre of the interpenetration, weights
//!    ∫ p(x, y)² dx over the longitudinal extent with p(x, y) = p(y) − x²/(2r): ∝ p(y)^{5/2}
//!    (CONTACT's default "squared" gap weighting; its reference point is this centre projected
//!    vertically onto the rail surface). The contact angle is the same weighted mean of the rail
//!    inclination. The point is reported on the rail surface and, in wheel-profile coordinates,
//!    where it lies inside the undeformed wheel (so its rolling radius is smaller than the rigid
//!    wheel's at that lateral position by about the local interpenetration).
//! 3. **Roll.** The roll makes the axle heights of both sides equal with each side lowered by its
//!    own approach: g_R(φ) + d_R(φ) = g_L(φ) + d_L(φ) (fixed-point iteration on the rigid roll
//!    balance, which CONTACT's benchmark procedure also uses).
//!
//! The rigid search and table are unchanged; this is an extra, explicitly requested output.

use super::{ContactState, Geometry, Side};
use crate::error::{ContactError, Result};
use crate::hertz::{effective_modulus, hertz_relative, Elastic};

/// Options of the elastic reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticOptions {
    /// Vertical wheel load on each wheel \[N\] (the benchmark: 10 kN).
    pub wheel_load: f64,
    /// Wheel material.
    pub wheel: Elastic,
    /// Rail material.
    pub rail: Elastic,
    /// Interpenetration regions closer than this (laterally) form one patch \[m\] (CONTACT's D_SEP,
    /// 8 mm in the Manchester benchmark).
    pub patch_separation: f64,
}

impl Default for ElasticOptions {
    fn default() -> Self {
        ElasticOptions {
            wheel_load: 1e4,
            wheel: Elastic::STEEL,
            rail: Elastic::STEEL,
            patch_separation: 8e-3,
        }
    }
}

/// The elastic contact of one wheel: the reference point of its main patch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElasticContact {
    /// Vertical approach of the wheel beyond rigid touching \[m\].
    pub approach: f64,
    /// Normal approach of the main patch (vertical approach × cos δ at its deepest point) \[m\].
    pub normal_approach: f64,
    /// Normal force of the main patch \[N\].
    pub normal_force: f64,
    /// Reference point in wheel-profile coordinates (canonical) \[m\].
    pub wheel_y: f64,
    /// Wheel-profile z of the reference point \[m\] (it lies inside the undeformed wheel).
    pub wheel_z: f64,
    /// Rolling radius at the reference point, r0 + wheel_z \[m\].
    pub radius: f64,
    /// Reference point on the rail, the rail profile's own coordinates \[m\].
    pub rail_y: f64,
    /// Rail-profile z of the reference point, own coordinates \[m\].
    pub rail_z: f64,
    /// Lateral position of the reference point in the track frame \[m\].
    pub track_y: f64,
    /// Weighted contact angle of the main patch \[rad\] (docs/conventions.md).
    pub angle: f64,
    /// Lateral extent of the main patch's interpenetration, along the track y \[m\].
    pub width: f64,
    /// Number of patches on this wheel.
    pub n_patches: u32,
}

/// The elastic state of the wheelset at one lateral displacement.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElasticState {
    /// Lateral displacement \[m\].
    pub y: f64,
    /// Roll \[rad\], balancing the two sides' approaches.
    pub roll: f64,
    /// Axle-centre vertical position \[m\] (down), including the approach.
    pub z_axle: f64,
    /// Left wheel.
    pub left: ElasticContact,
    /// Right wheel.
    pub right: ElasticContact,
}

/// Per wheel node over the rail at a pose (axle at z_c = 0).
struct Node {
    yt: f64,
    yr: f64,
    gap: f64,
    /// Rail slope dz/dy at the node (contact angle atan(−dz)) \[-\].
    dz: f64,
    /// cos of the contact angle \[-\].
    cos: f64,
    /// Rolling radius of the node \[m\].
    radius: f64,
}

struct Patch {
    lo: usize,
    hi: usize,
    force: f64,
    depth_n: f64,
    cos_deepest: f64,
}

/// The wheel nodes over the rail whose gap is within [`MAX_APPROACH`] of the smallest (a
/// contiguous range), and that smallest gap.
fn nodes(g: &Geometry, s: &Side, y: f64, roll: f64) -> (Vec<Node>, f64) {
    let t = g.trig(roll);
    let all: Vec<Option<(f64, f64, f64)>> = s
        .arms
        .iter()
        .map(|&(arm, zarm)| g.circle_gap(s, y, &t, arm, zarm))
        .collect();
    let gmin = all
        .iter()
        .flatten()
        .map(|v| v.1)
        .fold(f64::INFINITY, f64::min);
    let near = |v: &Option<(f64, f64, f64)>| v.is_some_and(|v| v.1 - gmin <= MAX_APPROACH);
    let (Some(first), Some(last)) = (all.iter().position(near), all.iter().rposition(near)) else {
        return (Vec::new(), gmin);
    };
    let lo = first.saturating_sub(1);
    let hi = (last + 1).min(all.len() - 1);
    let mut out = Vec::with_capacity(hi - lo + 1);
    for i in lo..=hi {
        if let Some((yr, gap, _)) = all[i] {
            if let Some((_, dz)) = s.rail.eval(yr) {
                out.push(Node {
                    yt: s.sign * (yr + s.a),
                    yr,
                    gap,
                    dz,
                    cos: 1.0 / (1.0 + dz * dz).sqrt(),
                    radius: s.arms[i].1,
                });
            }
        }
    }
    (out, gmin)
}

/// Largest vertical approach searched \[m\] (2 mm: far beyond any wheel load).
const MAX_APPROACH: f64 = 2e-3;

/// Normal force \[N\] of a Hertz contact with relative curvatures a, b \[1/m\] at normal approach
/// `delta` \[m\] (N ∝ δ^{3/2}).
fn hertz_force(a: f64, b: f64, e_star: f64, delta: f64) -> Result<f64> {
    let unit = hertz_relative(a, b, e_star, 1.0)?;
    Ok((delta / unit.approach).powf(1.5))
}

/// The patches at vertical approach `d` \[m\] over `gmin` and their forces.
fn patches(ns: &[Node], gmin: f64, d: f64, sep: f64, e_star: f64) -> Result<Vec<Patch>> {
    let pen = |n: &Node| d - (n.gap - gmin);
    // connected runs of positive interpenetration
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < ns.len() {
        if pen(&ns[i]) > 0.0 {
            let lo = i;
            while i + 1 < ns.len() && pen(&ns[i + 1]) > 0.0 {
                i += 1;
            }
            runs.push((lo, i));
        }
        i += 1;
    }
    // combine runs laterally closer than `sep`
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for r in runs {
        match merged.last_mut() {
            Some(m) if (ns[r.0].yt - ns[m.1].yt).abs() < sep => m.1 = r.1,
            _ => merged.push(r),
        }
    }
    let mut out = Vec::with_capacity(merged.len());
    for (lo, hi) in merged {
        let (mut jmax, mut pmax) = (lo, f64::NEG_INFINITY);
        let mut integral = 0.0;
        for j in lo..=hi {
            let p = pen(&ns[j]);
            if p > pmax {
                pmax = p;
                jmax = j;
            }
            if p > 0.0 {
                let c = ns[j].cos;
                let dy = if j + 1 < ns.len() {
                    (ns[j + 1].yt - ns[j].yt).abs()
                } else {
                    (ns[j].yt - ns[j - 1].yt).abs()
                };
                // normal interpenetration p·cos α over the arc length dy / cos α
                let pn = p * c;
                integral += pn * pn.sqrt() * dy / c;
            }
        }
        let c0 = ns[jmax].cos;
        let depth_n = pmax * c0;
        let a = 0.5 * c0 / ns[jmax].radius;
        let b = (3.0 * std::f64::consts::PI / 8.0 * depth_n * depth_n / integral).powi(2);
        let force = if integral > 0.0 && b.is_finite() && b > 0.0 {
            hertz_force(a, b, e_star, depth_n)?
        } else {
            0.0
        };
        out.push(Patch {
            lo,
            hi,
            force,
            depth_n,
            cos_deepest: c0,
        });
    }
    Ok(out)
}

fn vertical_load(ps: &[Patch]) -> f64 {
    ps.iter().map(|p| p.force * p.cos_deepest).sum()
}

impl Geometry {
    /// Vertical approach \[m\] of one side at a pose that carries the wheel load, and the side's
    /// elastic contact (axle heights relative to z_c = 0; `z_axle` is filled in by the caller).
    fn elastic_side(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        opts: &ElasticOptions,
        e_star: f64,
    ) -> Result<(f64, f64, ElasticContact)> {
        let (ns, gmin) = nodes(self, s, y, roll);
        if !gmin.is_finite() || ns.is_empty() {
            return Err(super::no_overlap(y, roll));
        }
        let sep = opts.patch_separation;
        let load =
            |d: f64| -> Result<f64> { Ok(vertical_load(&patches(&ns, gmin, d, sep, e_star)?)) };
        // bracket: the approach grows from 0; 2 mm is far beyond any wheel load
        let (mut lo, mut hi) = (0.0, 1e-6);
        while load(hi)? < opts.wheel_load {
            lo = hi;
            hi *= 2.0;
            if hi > MAX_APPROACH {
                return Err(ContactError::Convergence {
                    what: "elastic approach (no approach below 2 mm carries the wheel load)",
                    iterations: 12,
                    residual: opts.wheel_load,
                });
            }
        }
        // only the contiguous node range that can interpenetrate at the bracket's top matters
        let first = ns.iter().position(|n| n.gap - gmin <= hi).unwrap_or(0);
        let last = ns
            .iter()
            .rposition(|n| n.gap - gmin <= hi)
            .unwrap_or(ns.len() - 1);
        let lo_i = first.saturating_sub(1);
        let ns = &ns[lo_i..=(last + 1).min(ns.len() - 1)];
        let load =
            |d: f64| -> Result<f64> { Ok(vertical_load(&patches(ns, gmin, d, sep, e_star)?)) };
        // Illinois regula falsi on ln(load) against ln(d) (load ≈ c·d^{3/2…2}: nearly linear),
        // bisecting when the bracket's low end carries nothing
        let target = opts.wheel_load.ln();
        let (mut flo, mut fhi) = (f64::NAN, load(hi)?.ln() - target);
        let mut d = hi;
        for _ in 0..100 {
            if flo.is_nan() && lo > 0.0 {
                flo = load(lo)?.ln() - target;
            }
            let next = if lo > 0.0 && flo.is_finite() && fhi.is_finite() && fhi != flo {
                let (ul, uh) = (lo.ln(), hi.ln());
                (uh - fhi * (uh - ul) / (fhi - flo)).exp()
            } else {
                0.5 * (lo + hi)
            };
            let next = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            let f = load(next)?.ln() - target;
            d = next;
            if f.abs() < 1e-12 || (hi - lo) < 1e-12 * hi {
                break;
            }
            if f < 0.0 {
                lo = next;
                flo = f;
                fhi *= 0.5;
            } else {
                hi = next;
                fhi = f;
                flo *= 0.5;
            }
        }
        let ps = patches(ns, gmin, d, sep, e_star)?;
        let main = ps
            .iter()
            .max_by(|a, b| a.force.total_cmp(&b.force))
            .ok_or_else(|| super::no_overlap(y, roll))?;
        // weighted centre: weights ∝ p^{5/2} (squared interpenetration integrated along x)
        let (mut sw, mut swy, mut swa) = (0.0, 0.0, 0.0);
        for n in &ns[main.lo..=main.hi] {
            let p = d - (n.gap - gmin);
            if p > 0.0 {
                let w = p * p * p.sqrt();
                sw += w;
                swy += w * n.yr;
                swa += w * (-n.dz).atan();
            }
        }
        let yr_c = swy / sw;
        let angle = swa / sw;
        let (zr_c, _) = s
            .rail
            .eval(yr_c)
            .ok_or_else(|| super::no_overlap(y, roll))?;
        let yt_c = s.sign * (yr_c + s.a);
        // wheelset frame of this side: axle at z = gmin + d (down)
        let z_ax = gmin + d;
        let (dy, dz) = (yt_c - y, zr_c - z_ax);
        let (ybig, zbig) = if self.opts.classical_kinematics {
            (dy, dz - dy * roll)
        } else {
            let (sn, cs) = roll.sin_cos();
            (dy * cs + dz * sn, -dy * sn + dz * cs)
        };
        let (rs, rc) = (-s.rail_rot).sin_cos();
        let r0 = self.track.nominal_radius;
        let contact = ElasticContact {
            approach: d,
            normal_approach: main.depth_n,
            normal_force: main.force,
            wheel_y: s.sign * ybig - s.b,
            wheel_z: zbig - r0,
            radius: zbig,
            rail_y: yr_c * rc - zr_c * rs,
            rail_z: yr_c * rs + zr_c * rc,
            track_y: yt_c,
            angle,
            width: (ns[main.hi].yt - ns[main.lo].yt).abs(),
            n_patches: ps.len() as u32,
        };
        Ok((gmin, d, contact))
    }

    /// The elastic contact reference points at lateral displacement `y` \[m\] for a wheel load (see
    /// the module docs of `elastic`): starts from the rigid solution and balances the roll with
    /// both sides' approaches.
    pub fn solve_elastic(
        &self,
        y: f64,
        roll_guess: f64,
        opts: &ElasticOptions,
    ) -> Result<ElasticState> {
        crate::error::positive("wheel_load", opts.wheel_load)?;
        crate::error::positive("patch_separation", opts.patch_separation)?;
        if self.yaw != 0.0 {
            return Err(ContactError::InvalidInput {
                name: "yaw",
                value: self.yaw,
                reason: "the elastic reference point is implemented for an unyawed wheelset",
            });
        }
        let e_star = effective_modulus(&opts.wheel, &opts.rail)?;
        let rigid: ContactState = self.solve(y, roll_guess)?;
        let mut roll = rigid.roll;
        let mut offset = 0.0;
        for _ in 0..6 {
            let (_, dl, _) = self.elastic_side(&self.left, y, roll, opts, e_star)?;
            let (_, dr, _) = self.elastic_side(&self.right, y, roll, opts, e_star)?;
            let next = dr - dl;
            let converged = (next - offset).abs() < 1e-10;
            offset = next;
            roll = self.roll_root(&|phi| self.balance(y, phi).map(|f| f + offset), roll)?;
            if converged {
                break;
            }
        }
        let (gl, dl, left) = self.elastic_side(&self.left, y, roll, opts, e_star)?;
        let (gr, dr, right) = self.elastic_side(&self.right, y, roll, opts, e_star)?;
        Ok(ElasticState {
            y,
            roll,
            z_axle: 0.5 * (gl + dl + gr + dr),
            left,
            right,
        })
    }

    /// [`Geometry::solve_elastic`] at every y of `ys` \[m\] (in order, each row starting from the
    /// previous roll).
    pub fn table_elastic(&self, ys: &[f64], opts: &ElasticOptions) -> Result<Vec<ElasticState>> {
        let mut out = Vec::with_capacity(ys.len());
        let mut guess = 0.0;
        for &y in ys {
            crate::cancel::check(out.len())?;
            let s = self.solve_elastic(y, guess, opts)?;
            guess = s.roll;
            out.push(s);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{SearchOptions, Track};
    use crate::hertz::{hertz, Curvatures, HertzInput};
    use crate::profile::builtin;

    /// A cone on a crowned (circular) rail head is a Hertzian gap: the approach must be Hertz's and
    /// the reference point the rigid contact point.
    #[test]
    fn hertzian_gap_gives_hertz_approach() {
        let w = builtin("CONE_1_40").unwrap();
        let r = builtin("CROWNED_RAIL").unwrap();
        let g =
            Geometry::new(&w, &w, &r, &r, &Track::default(), &SearchOptions::default()).unwrap();
        let y = 0.002;
        let rigid = g.solve(y, 0.0).unwrap();
        let el = g.solve_elastic(y, 0.0, &ElasticOptions::default()).unwrap();
        let c = rigid.right;
        let h = hertz(&HertzInput {
            body1: Curvatures {
                x: c.wheel_curvature_rolling,
                y: c.wheel_curvature_lateral,
            },
            body2: Curvatures {
                x: 0.0,
                y: c.rail_curvature_lateral,
            },
            angle: 0.0,
            material1: Elastic::STEEL,
            material2: Elastic::STEEL,
            normal_force: 1e4 / c.angle.cos(),
        })
        .unwrap();
        let e = el.right;
        assert!(
            (e.normal_approach / h.approach - 1.0).abs() < 0.01,
            "approach {} vs Hertz {}",
            e.normal_approach,
            h.approach
        );
        // the interpenetration half-width is that of the rigid overlap at the approach,
        // √(δ/B) with Hertz's lateral relative curvature B, to the grid step (0.05 mm)
        let half = (e.normal_approach / h.curvature_b).sqrt();
        assert!(
            (0.5 * e.width - half).abs() < 6e-5,
            "{} vs {half}",
            0.5 * e.width
        );
        assert!(
            (e.wheel_y - c.wheel_y).abs() < 2e-5,
            "{} vs {}",
            e.wheel_y,
            c.wheel_y
        );
        assert!((e.rail_y - c.rail_y).abs() < 2e-5);
        // the reference point lies inside the undeformed wheel by about the approach
        assert!((c.radius - e.radius - e.approach).abs() < 0.1 * e.approach);
        assert_eq!(e.n_patches, 1);
    }
}
