//! Designed (built-in) profiles, generated from their geometric definitions — never from point
//! files. All are returned in the canonical right-side frame of [`crate::profile`], upright
//! (rails not canted), in metres.
//!
//! - **S1002** wheel: the piecewise definition of EN 13715 (sections A–H: a 1:15 line, two
//!   polynomials of degree 8 and 7, a line and four circular arcs, lateral coordinate −70…+60 mm
//!   from the tape circle, flange back at −70 mm). The section coefficients and bounds are those of
//!   the standard as tabulated by H. Netter (DLR Oberpfaffenhofen); they are facts of the
//!   standard and are quoted in [`S1002_SECTIONS`].
//! - **UIC60 (60E1)** rail head (EN 13674-1): crown R300 to ±10.228 mm, R80 to ±26.0265 mm, R13
//!   ending tangent to the 1:20 inclined head side, which gives the 72.0 mm head width of the
//!   drawing (a check, not an input). The head side is continued as the 1:20 line to 30 mm below
//!   the crown; the rest of the section (fishing surfaces, web) is not needed for contact.
//! - **Parametric conical wheel with flange** ([`ConicalWheel`], e.g. taper 1:20 standing in for
//!   the new AAR 1:20 tread, or 1:40): a straight taper, a throat arc, a straight flank at the
//!   flange angle, a rounded flange top at the flange height and a back face. **A parametric
//!   approximation**, not the AAR drawing.
//! - **Parametric crowned rail head** ([`CrownedRail`], e.g. 10 in crown radius standing in for
//!   North-American rail): a crown arc and a gauge-corner arc ending tangent to the head side at the
//!   given head width. **A parametric approximation**, not an AREMA drawing.

// `!(a > b)` is deliberate: it also rejects NaN; index loops mirror the matrix formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use super::{Profile, ProfileKind};
use crate::error::{ContactError, Result};

/// Section bounds of S1002 \[mm\] (from the flange back to the field side): H, G, F, E, D, C, B, A.
pub const S1002_BOUNDS: [f64; 9] = [
    -70.0,
    -62.764705882,
    -49.662510381,
    -39.764473993,
    -38.426669071,
    -35.0,
    -26.0,
    32.15796,
    60.0,
];

/// The EN 13715 S1002 section coefficients, as tabulated by H. Netter (DLR):
/// A: F = AA − BA·s; B: F = AB − BB s + CB s² − DB s³ + EB s⁴ − FB s⁵ + GB s⁶ − HB s⁷ + IB s⁸;
/// C: F = −AC − BC s − CC s² − … − HC s⁷; D: F = AD − √(BD² − (s + CD)²); E: F = −AE − BE s;
/// F, G, H: F = A + √(B² − (s + C)²). s and F in mm, F positive towards larger radius.
pub const S1002_SECTIONS: S1002Coefficients = S1002Coefficients {
    a: [1.364323640, 0.066666667],
    b: [
        0.0,
        3.358537058e-02,
        1.565681624e-03,
        2.810427944e-05,
        5.844240864e-08,
        1.562379023e-08,
        5.309217349e-15,
        5.957839843e-12,
        2.646656573e-13,
    ],
    c: [
        4.320221063e+03,
        1.038384026e+03,
        1.065501873e+02,
        6.051367875,
        2.054332446e-01,
        4.169739389e-03,
        4.687195829e-05,
        2.252755540e-07,
    ],
    d: [16.446, 13.0, 26.210665],
    e: [93.576667419, 2.747477419],
    f: [8.834924130, 20.0, 58.558326413],
    g: [16.0, 12.0, 55.0],
    h: [9.519259302, 20.5, 49.5],
};

/// Coefficient table of the S1002 definition (see [`S1002_SECTIONS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct S1002Coefficients {
    /// Section A (line).
    pub a: [f64; 2],
    /// Section B (degree-8 polynomial, alternating signs).
    pub b: [f64; 9],
    /// Section C (degree-7 polynomial, all negative).
    pub c: [f64; 8],
    /// Section D (arc, concave).
    pub d: [f64; 3],
    /// Section E (line).
    pub e: [f64; 2],
    /// Section F (arc).
    pub f: [f64; 3],
    /// Section G (arc, flange top).
    pub g: [f64; 3],
    /// Section H (arc, flange back).
    pub h: [f64; 3],
}

/// S1002 height F(s) \[mm\] over the tape circle at lateral position s \[mm\] (−70 ≤ s ≤ 60).
pub fn s1002_height_mm(s: f64) -> f64 {
    let k = &S1002_SECTIONS;
    let b = &S1002_BOUNDS;
    let root = |r: f64, c: f64| (r * r - (s + c) * (s + c)).max(0.0).sqrt();
    if s < b[1] {
        k.h[0] + root(k.h[1], k.h[2])
    } else if s < b[2] {
        k.g[0] + root(k.g[1], k.g[2])
    } else if s < b[3] {
        k.f[0] + root(k.f[1], k.f[2])
    } else if s < b[4] {
        -k.e[0] - k.e[1] * s
    } else if s < b[5] {
        k.d[0] - root(k.d[1], k.d[2])
    } else if s < b[6] {
        -(0..8).map(|i| k.c[i] * s.powi(i as i32)).sum::<f64>()
    } else if s < b[7] {
        (0..9)
            .map(|i| {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                sign * k.b[i] * s.powi(i as i32)
            })
            .sum::<f64>()
    } else {
        k.a[0] - k.a[1] * s
    }
}

/// The S1002 wheel, sampled every `step` \[m\] (0.1 mm if `None`) from −70 to +60 mm.
pub fn s1002(step: Option<f64>) -> Result<Profile> {
    let h = step.unwrap_or(1e-4) * 1e3;
    if !(h.is_finite() && h > 1e-3 && h <= 5.0) {
        return Err(ContactError::InvalidInput {
            name: "step",
            value: h * 1e-3,
            reason: "must be between 1e-6 and 5e-3 m",
        });
    }
    let n = ((130.0 / h).ceil() as usize).max(10);
    let mut y = Vec::with_capacity(n + 1);
    let mut z = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let s = -70.0 + 130.0 * i as f64 / n as f64;
        y.push(s * 1e-3);
        z.push(s1002_height_mm(s) * 1e-3);
    }
    let mut p = Profile::new(ProfileKind::Wheel, "S1002", y, z, None)?;
    p.flange_back = Some(-0.070);
    Ok(p)
}

/// Points of a symmetric rail head made of tangent arcs `radii[i]` \[m\], arc i ending at half-width
/// `ends[i]` \[m\] (all but the last), the last arc ending tangent to a head side of inclination
/// `side_slope` (dz/dy, e.g. 20 for 1:20), the side continued down to depth `depth` \[m\].
fn arc_head(
    name: &str,
    radii: &[f64],
    ends: &[f64],
    side_slope: f64,
    depth: f64,
    ds: f64,
) -> Result<Profile> {
    // right half, from the crown outwards, angle θ = slope angle of the surface
    let mut hy = vec![0.0];
    let mut hz = vec![0.0];
    let (mut cy, mut cz) = (0.0, radii[0]);
    let mut theta = 0.0_f64;
    for (i, &r) in radii.iter().enumerate() {
        if i > 0 {
            // new centre on the common normal
            let (py, pz) = (
                cy + radii[i - 1] * theta.sin(),
                cz - radii[i - 1] * theta.cos(),
            );
            cy = py - r * theta.sin();
            cz = pz + r * theta.cos();
        }
        let t_end = match ends.get(i) {
            Some(&ye) => {
                let s = (ye - cy) / r;
                if !(-1.0..=1.0).contains(&s) {
                    return Err(ContactError::InvalidInput {
                        name: "head geometry",
                        value: ye,
                        reason: "arc end outside the arc's reach",
                    });
                }
                s.asin()
            }
            None => side_slope.atan(),
        };
        if t_end <= theta {
            return Err(ContactError::InvalidInput {
                name: "head geometry",
                value: t_end,
                reason: "arcs must turn monotonically towards the head side",
            });
        }
        let n = (((t_end - theta) * r / ds).ceil() as usize).max(2);
        for k in 1..=n {
            let t = theta + (t_end - theta) * k as f64 / n as f64;
            hy.push(cy + r * t.sin());
            hz.push(cz - r * t.cos());
        }
        theta = t_end;
    }
    let (y0, z0) = (*hy.last().unwrap_or(&0.0), *hz.last().unwrap_or(&0.0));
    if depth > z0 {
        let len = (depth - z0) / theta.sin();
        let n = ((len / ds).ceil() as usize).max(2);
        for k in 1..=n {
            let l = len * k as f64 / n as f64;
            hy.push(y0 + l * theta.cos());
            hz.push(z0 + l * theta.sin());
        }
    }
    let mut y: Vec<f64> = hy.iter().rev().map(|v| -v).collect();
    let mut z: Vec<f64> = hz.iter().rev().copied().collect();
    y.pop();
    z.pop();
    y.extend_from_slice(&hy);
    z.extend_from_slice(&hz);
    Profile::new(ProfileKind::Rail, name, y, z, None)
}

/// The UIC60 (60E1) rail head, upright, crown at (0, 0); see the module docs.
pub fn uic60() -> Result<Profile> {
    arc_head(
        "UIC60",
        &[0.300, 0.080, 0.013],
        &[0.010228, 0.0260265],
        20.0,
        0.030,
        1e-4,
    )
}

/// Parameters of the parametric crowned rail head (a parametric approximation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrownedRail {
    /// Crown radius \[m\] (default 0.254 = 10 in).
    pub crown_radius: f64,
    /// Gauge-corner radius \[m\] (default 0.0254 = 1 in).
    pub corner_radius: f64,
    /// Head width \[m\] (default 0.0746 = 2 15/16 in).
    pub head_width: f64,
    /// Head side inclination dz/dy (default 20, i.e. 1:20 from vertical).
    pub side_slope: f64,
}

impl Default for CrownedRail {
    fn default() -> Self {
        CrownedRail {
            crown_radius: 0.254,
            corner_radius: 0.0254,
            head_width: 0.0746,
            side_slope: 20.0,
        }
    }
}

/// The parametric crowned rail head (a parametric approximation of a North-American rail).
pub fn crowned_rail(p: &CrownedRail) -> Result<Profile> {
    let ok = |name: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(ContactError::InvalidInput {
                name,
                value: v,
                reason: "must be finite and > 0",
            })
        }
    };
    let rc = ok("crown_radius", p.crown_radius)?;
    let rg = ok("corner_radius", p.corner_radius)?;
    let w = ok("head_width", p.head_width)?;
    let slope = ok("side_slope", p.side_slope)?;
    if rg >= rc {
        return Err(ContactError::InvalidInput {
            name: "corner_radius",
            value: rg,
            reason: "must be smaller than the crown radius",
        });
    }
    let t3 = slope.atan();
    let s1 = (0.5 * w - rg * t3.sin()) / (rc - rg);
    if !(s1 > 0.0 && s1 < t3.sin()) {
        return Err(ContactError::InvalidInput {
            name: "head_width",
            value: w,
            reason: "incompatible with the crown and corner radii",
        });
    }
    arc_head("CROWNED_RAIL", &[rc, rg], &[rc * s1], slope, 0.030, 1e-4)
}

/// Parameters of the parametric conical wheel with a flange (a parametric approximation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConicalWheel {
    /// Tread taper dz/dy (0.05 for 1:20, 0.025 for 1:40) \[-\].
    pub taper: f64,
    /// Flank angle to the axle \[rad\] (default 75°).
    pub flange_angle: f64,
    /// Height of the flange top over the tape circle \[m\] (default 0.0254).
    pub flange_height: f64,
    /// Throat radius \[m\] (default 0.0159 = 5/8 in).
    pub throat_radius: f64,
    /// Radius between the flank and the flange top \[m\] (default 0.008).
    pub tip_radius: f64,
    /// Flange thickness measured 10 mm above the tape circle from the back face \[m\] (default 0.030).
    pub flange_thickness: f64,
    /// Lateral position of the flange back from the tape circle \[m\] (default −0.070).
    pub flange_back: f64,
    /// Field-side end of the tread \[m\] (default 0.060).
    pub tread_end: f64,
}

impl ConicalWheel {
    /// Defaults with the given taper.
    pub fn with_taper(taper: f64) -> ConicalWheel {
        ConicalWheel {
            taper,
            ..ConicalWheel::default()
        }
    }
}

impl Default for ConicalWheel {
    fn default() -> Self {
        ConicalWheel {
            taper: 0.05,
            flange_angle: 75f64.to_radians(),
            flange_height: 0.0254,
            throat_radius: 0.0159,
            tip_radius: 0.008,
            flange_thickness: 0.030,
            flange_back: -0.070,
            tread_end: 0.060,
        }
    }
}

type V = (f64, f64);

fn intersect(a: V, u: V, b: V, v: V) -> Option<V> {
    let den = u.0 * v.1 - u.1 * v.0;
    if den.abs() < 1e-14 {
        return None;
    }
    let t = ((b.0 - a.0) * v.1 - (b.1 - a.1) * v.0) / den;
    Some((a.0 + t * u.0, a.1 + t * u.1))
}

/// Append a fillet of radius r at corner x between incoming direction u and outgoing v, first
/// removing the straight points (after index `keep`) that lie beyond the fillet's start.
/// Returns the new protected length.
fn fillet(pts: &mut Vec<V>, keep: usize, x: V, u: V, v: V, r: f64, ds: f64) -> Result<usize> {
    let cross = u.0 * v.1 - u.1 * v.0;
    let dot = u.0 * v.0 + u.1 * v.1;
    let turn = cross.atan2(dot);
    let d = r * (0.5 * turn.abs()).tan();
    let t1 = (x.0 - d * u.0, x.1 - d * u.1);
    let sgn = turn.signum();
    let nrm = (-u.1 * sgn, u.0 * sgn);
    let c = (t1.0 + r * nrm.0, t1.1 + r * nrm.1);
    while pts.len() > keep {
        let last = pts[pts.len() - 1];
        if (last.0 - t1.0) * u.0 + (last.1 - t1.1) * u.1 > -1e-12 {
            pts.pop();
        } else {
            break;
        }
    }
    if pts.len() <= keep {
        return Err(ContactError::InvalidInput {
            name: "wheel geometry",
            value: r,
            reason: "a fillet radius is too large for the straight parts",
        });
    }
    let a0 = (t1.1 - c.1).atan2(t1.0 - c.0);
    let n = (((turn.abs() * r) / ds).ceil() as usize).max(2);
    for k in 0..=n {
        let a = a0 + turn * k as f64 / n as f64;
        pts.push((c.0 + r * a.cos(), c.1 + r * a.sin()));
    }
    // straight points towards the next corner, sampled up to it
    let end = pts[pts.len() - 1];
    let keep = pts.len();
    let n = 2000;
    for k in 1..=n {
        let l = 0.2 * k as f64 / n as f64;
        pts.push((end.0 + l * v.0, end.1 + l * v.1));
    }
    Ok(keep)
}

/// The parametric conical wheel with a flange (canonical frame, see the module docs).
pub fn conical_wheel(p: &ConicalWheel) -> Result<Profile> {
    let chk = |name: &'static str, v: f64, lo: f64, hi: f64| {
        if v.is_finite() && v > lo && v < hi {
            Ok(v)
        } else {
            Err(ContactError::InvalidInput {
                name,
                value: v,
                reason: "outside its plausible range",
            })
        }
    };
    let taper = chk("taper", p.taper, -1e-12, 0.5)?;
    let alpha = chk("flange_angle", p.flange_angle, 0.3, 1.5)?;
    let h = chk("flange_height", p.flange_height, 0.012, 0.05)?;
    let rt = chk("throat_radius", p.throat_radius, 0.0, 0.1)?;
    let rf = chk("tip_radius", p.tip_radius, 0.0, 0.05)?;
    let tf = chk("flange_thickness", p.flange_thickness, 0.01, 0.06)?;
    let yfb = chk("flange_back", p.flange_back, -0.2, -0.02)?;
    let ye = chk("tread_end", p.tread_end, 0.01, 0.2)?;
    let ds = 1e-4;
    let n1 = (1.0f64 + taper * taper).sqrt();
    let u1 = (-1.0 / n1, taper / n1); // along the tread towards the flange (z = −taper·y)
    let u2 = (-alpha.cos(), alpha.sin()); // up the flank
    let u3 = (-1.0, 0.0); // along the flange top
    let beta = 85f64.to_radians();
    let u4 = (-beta.cos(), -beta.sin()); // down the back face
    let start = (ye, -taper * ye);
    let pf = (yfb + tf, 0.010);
    let pb = (yfb, 0.010);
    let top = (0.0, h);
    let bad = || ContactError::InvalidInput {
        name: "wheel geometry",
        value: h,
        reason: "lines do not intersect",
    };
    let x12 = intersect(start, u1, pf, u2).ok_or_else(bad)?;
    let x23 = intersect(pf, u2, top, u3).ok_or_else(bad)?;
    let x34 = intersect(top, u3, pb, u4).ok_or_else(bad)?;
    let mut pts: Vec<V> = Vec::new();
    let n0 = (((start.0 - x12.0).hypot(start.1 - x12.1) / ds).ceil() as usize).max(2);
    for k in 0..=n0 {
        let t = k as f64 / n0 as f64;
        pts.push((
            start.0 + t * (x12.0 - start.0),
            start.1 + t * (x12.1 - start.1),
        ));
    }
    let keep = fillet(&mut pts, 1, x12, u1, u2, rt, ds)?;
    let keep = fillet(&mut pts, keep, x23, u2, u3, rf, ds)?;
    let keep = fillet(&mut pts, keep, x34, u3, u4, 0.5 * rf, ds)?;
    pts.truncate(keep);
    let last = *pts.last().ok_or_else(bad)?;
    let end_z = 0.005;
    if last.1 > end_z {
        let len = (last.1 - end_z) / beta.sin();
        let n = ((len / ds).ceil() as usize).max(2);
        for k in 1..=n {
            let l = len * k as f64 / n as f64;
            pts.push((last.0 + l * u4.0, last.1 + l * u4.1));
        }
    }
    // remove points that do not advance (fillet joints), then order by ascending y
    let mut y = Vec::with_capacity(pts.len());
    let mut z = Vec::with_capacity(pts.len());
    for &(a, b) in pts.iter().rev() {
        if y.last().is_none_or(|&l: &f64| a > l + 1e-9) {
            y.push(a);
            z.push(b);
        }
    }
    let name = format!("CONE_1_{:.0}", if taper > 0.0 { 1.0 / taper } else { 0.0 });
    let mut prof = Profile::new(ProfileKind::Wheel, name, y, z, None)?;
    prof.flange_back = Some(yfb);
    Ok(prof)
}

/// Names of the built-in profiles, with a one-line description each.
pub fn builtin_names() -> Vec<(&'static str, &'static str)> {
    vec![
        ("S1002", "wheel, EN 13715 S1002 (piecewise definition of the standard)"),
        ("UIC60", "rail, UIC60 / 60E1 head (R300/R80/R13 arcs, 1:20 sides), upright"),
        ("CONE_1_20", "wheel, parametric conical tread 1:20 with flange (approximation of the AAR 1:20 wheel)"),
        ("CONE_1_40", "wheel, parametric conical tread 1:40 with flange (parametric approximation)"),
        ("CROWNED_RAIL", "rail, parametric crowned head: 10 in crown, 1 in corner, 2 15/16 in wide (approximation of North-American rail)"),
    ]
}

/// A built-in profile by name (case-insensitive; `60E1` is an alias of `UIC60`).
pub fn builtin(name: &str) -> Result<Profile> {
    match name.to_ascii_uppercase().as_str() {
        "S1002" => s1002(None),
        "UIC60" | "60E1" => uic60(),
        "CONE_1_20" => conical_wheel(&ConicalWheel::with_taper(0.05)),
        "CONE_1_40" => conical_wheel(&ConicalWheel::with_taper(0.025)),
        "CROWNED_RAIL" => crowned_rail(&CrownedRail::default()),
        _ => Err(ContactError::InvalidProfile(format!(
            "'{name}' is neither a file nor a built-in profile ({})",
            builtin_names()
                .iter()
                .map(|n| n.0)
                .collect::<Vec<_>>()
                .join(", ")
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s1002_is_continuous_at_section_bounds() {
        // the standard's sections join to within 1e-3 mm (rounded coefficients)
        for &b in &S1002_BOUNDS[1..8] {
            let l = s1002_height_mm(b - 1e-9);
            let r = s1002_height_mm(b + 1e-9);
            assert!((l - r).abs() < 2e-3, "jump {} at {b}", l - r);
        }
        assert!(s1002_height_mm(0.0).abs() < 1e-12);
        // flange top 28 mm over the tape circle at s = −55 (section G: 16 + 12)
        assert!((s1002_height_mm(-55.0) - 28.0).abs() < 1e-12);
        let p = s1002(None).unwrap();
        assert_eq!(p.kind, ProfileKind::Wheel);
        p.require_function_of_y().unwrap();
    }

    #[test]
    fn uic60_head_width_is_72mm() {
        let p = uic60().unwrap();
        p.require_function_of_y().unwrap();
        // width at the end of the R13 arc: interpolate the side at depth where slope turns 1:20
        let i = p.y.iter().position(|&v| v >= 0.0).unwrap();
        assert!(p.z[i].abs() < 1e-9);
        // the R13 arc ends at |y| = 36.0 mm: check the point where z first exceeds the arc end depth
        let half =
            p.y.iter()
                .zip(&p.z)
                .filter(|(_, &z)| z < 0.0145)
                .map(|(y, _)| y.abs())
                .fold(0.0, f64::max);
        assert!((half - 0.036).abs() < 0.0006, "half width {half}");
    }

    #[test]
    fn parametric_profiles_build() {
        let w = conical_wheel(&ConicalWheel::default()).unwrap();
        w.require_function_of_y().unwrap();
        let tip = w.anchor();
        assert!((w.z[tip] - 0.0254).abs() < 1e-6);
        // on the tread the slope is the taper
        let i = w.y.iter().position(|&v| v > 0.02).unwrap();
        let s = (w.z[i + 1] - w.z[i]) / (w.y[i + 1] - w.y[i]);
        assert!((s + 0.05).abs() < 1e-9);
        let r = crowned_rail(&CrownedRail::default()).unwrap();
        r.require_function_of_y().unwrap();
        for (n, _) in builtin_names() {
            builtin(n).unwrap();
        }
        assert!(builtin("nope").is_err());
    }
}
