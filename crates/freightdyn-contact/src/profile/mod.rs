//! Wheel and rail profiles: readers, orientation, validation and designed profiles.
//!
//! # Internal representation
//!
//! Every [`Profile`] holds the cross-section of ONE wheel or rail as an ordered polyline in the
//! **canonical right-side frame** (the frame CONTACT calls "right-side profile", consistent with
//! `docs/conventions.md`):
//!
//! - lengths in metres \[m\];
//! - lateral `y` positive **towards the field side** (for the right wheel/rail this is the track's
//!   +y; the left wheel/rail use the mirror image, so their field side is the track's −y);
//! - vertical `z` positive **down** (the track's z);
//! - rails: `z` is depth below the profile's own origin (the top of a new rail is near z = 0);
//! - wheels: `z` is the increase of the wheel radius over the nominal radius at that point
//!   (a point lower on the wheel lies further from the axle), so the rolling radius at a wheel
//!   point is `r0 + z` (CONTACT: `ry = nom_radius + prw%z`). The flange therefore has large
//!   positive `z`, and lies at negative `y` (towards the track centre);
//! - points are ordered by arc length from the track-centre side to the field side (for a profile
//!   that is a function of y this is ascending y).
//!
//! Readers map their file coordinates to this frame: a unit factor (files in mm → ×1e-3), the
//! file's own processing options (SIMPACK `mirror.y`, `mirror.z`, `inversion`, `shift.y/z`), then
//! the caller's [`ReadOptions`] (`mirror_y`, `mirror_z`: z orientation auto-detected by default
//! from the side faces as CONTACT does: a rail's ends lie below its top, a wheel's ends have a
//! smaller radius than its flange tip). Every point keeps the 1-based line of the file it came
//! from, so validation errors can name it.
//!
//! "The profile's own coordinates" used by the geometry results are these canonical coordinates.
//! For a file already in canonical form (e.g. `MBench_UIC60_v3.prr`) they equal the file
//! coordinates; for a SIMPACK file with `mirror.y = 1` they are the mirrored file coordinates.

// `!(a > b)` is deliberate: it also rejects NaN; index loops mirror the matrix formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod designed;
mod readers;
pub mod spline;

pub use designed::{
    builtin, builtin_names, conical_wheel, crowned_rail, s1002, uic60, ConicalWheel, CrownedRail,
};
pub use readers::{
    read_csv, read_miniprof_ban, read_miniprof_whl, read_path, read_simpack, read_str, Format,
    MirrorZ, ReadOptions,
};

use crate::error::{ContactError, Result};

/// Whether a profile is a wheel or a rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProfileKind {
    /// A wheel profile (z = radius increase over the nominal radius, positive down).
    Wheel,
    /// A rail profile (z = depth, positive down).
    Rail,
}

impl ProfileKind {
    /// "wheel" or "rail".
    pub fn name(self) -> &'static str {
        match self {
            ProfileKind::Wheel => "wheel",
            ProfileKind::Rail => "rail",
        }
    }
}

/// Smallest number of points any profile must have (a cubic spline and the contact search need 4).
pub const MIN_POINTS: usize = 4;
/// Smallest plausible extent of a profile \[m\]: 5 mm (CONTACT uses the same bounds to detect unit
/// errors).
pub const MIN_EXTENT: f64 = 0.005;
/// Largest plausible extent of a profile \[m\]: 500 mm.
pub const MAX_EXTENT: f64 = 0.5;

/// A validated wheel or rail profile in the canonical right-side frame (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Wheel or rail.
    pub kind: ProfileKind,
    /// Name (file name or built-in name).
    pub name: String,
    /// Lateral coordinates \[m\], towards the field side.
    pub y: Vec<f64>,
    /// Vertical coordinates \[m\], positive down.
    pub z: Vec<f64>,
    /// 1-based source line of each point (0 for generated points).
    pub lines: Vec<usize>,
    /// Rail only: true when the rail cant is already built into the coordinates (the rail must
    /// then not be rotated again by the track cant).
    pub canted: bool,
    /// Wheel only: lateral position of the flange back in profile coordinates \[m\], when known
    /// (S1002: −0.070 m; MiniProf wheels: ≈ 0).
    pub flange_back: Option<f64>,
}

fn describe(lines: &[usize], i: usize) -> String {
    match lines.get(i) {
        Some(&l) if l > 0 => format!("point {} (line {l})", i + 1),
        _ => format!("point {}", i + 1),
    }
}

impl Profile {
    /// Build and validate a profile from canonical coordinates \[m\] (see the module docs).
    ///
    /// Rejected with [`ContactError::InvalidProfile`] naming the point (and line when known):
    /// non-finite coordinates, fewer than [`MIN_POINTS`] points, coincident consecutive points,
    /// an extent outside [`MIN_EXTENT`]..[`MAX_EXTENT`] (absurd units), and self-intersections.
    pub fn new(
        kind: ProfileKind,
        name: impl Into<String>,
        y: Vec<f64>,
        z: Vec<f64>,
        lines: Option<Vec<usize>>,
    ) -> Result<Profile> {
        let name = name.into();
        let lines = lines.unwrap_or_else(|| vec![0; y.len()]);
        let bad = |m: String| {
            Err(ContactError::InvalidProfile(format!(
                "{} '{name}': {m}",
                kind.name()
            )))
        };
        if y.len() != z.len() || lines.len() != y.len() {
            return bad(format!("{} y values but {} z values", y.len(), z.len()));
        }
        for i in 0..y.len() {
            if !y[i].is_finite() || !z[i].is_finite() {
                return bad(format!(
                    "{} is not finite (y = {}, z = {})",
                    describe(&lines, i),
                    y[i],
                    z[i]
                ));
            }
        }
        if y.len() < MIN_POINTS {
            return bad(format!(
                "{} points, at least {MIN_POINTS} are needed",
                y.len()
            ));
        }
        let (ymin, ymax) = min_max(&y);
        let (zmin, zmax) = min_max(&z);
        let extent = (ymax - ymin).hypot(zmax - zmin);
        if !(MIN_EXTENT..=MAX_EXTENT).contains(&extent) {
            return bad(format!(
                "extent {:.6} m is outside {MIN_EXTENT}..{MAX_EXTENT} m: wrong length unit?",
                extent
            ));
        }
        let tiny = 1e-9 * extent;
        for i in 1..y.len() {
            if (y[i] - y[i - 1]).hypot(z[i] - z[i - 1]) <= tiny {
                return bad(format!(
                    "{} duplicates the previous point",
                    describe(&lines, i)
                ));
            }
        }
        if let Some((i, j)) = self_intersection(&y, &z) {
            return bad(format!(
                "the segment ending at {} crosses the segment ending at {}",
                describe(&lines, i + 1),
                describe(&lines, j + 1)
            ));
        }
        Ok(Profile {
            kind,
            name,
            y,
            z,
            lines,
            canted: false,
            flange_back: None,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// True when the profile has no points (never for a validated profile).
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Check that the lateral coordinate increases strictly along the points (the profile is a
    /// function z(y)); the error names the first offending point.
    pub fn require_function_of_y(&self) -> Result<()> {
        for i in 1..self.y.len() {
            if self.y[i] <= self.y[i - 1] {
                return Err(ContactError::InvalidProfile(format!(
                    "{} '{}': {} does not increase y (y = {} after {}): a function of y is required",
                    self.kind.name(),
                    self.name,
                    describe(&self.lines, i),
                    self.y[i],
                    self.y[i - 1]
                )));
            }
        }
        Ok(())
    }

    /// The profile mirrored about z (y → −y), points re-ordered so that they still run from the
    /// track-centre side to the field side.
    pub fn mirrored_y(&self) -> Profile {
        let mut p = self.clone();
        p.y = self.y.iter().rev().map(|v| -v).collect();
        p.z = self.z.iter().rev().copied().collect();
        p.lines = self.lines.iter().rev().copied().collect();
        p.flange_back = self.flange_back.map(|v| -v);
        p
    }

    /// The profile rotated about the x axis by `angle` \[rad\] (positive lowers the +y side:
    /// z' = z·cos + y·sin, y' = y·cos − z·sin), e.g. to cant an upright rail: a right rail inclined
    /// towards the track centre by a cant c (1:40 → c = atan(1/40)) is `rotated(-c)`.
    pub fn rotated(&self, angle: f64) -> Profile {
        let (s, c) = angle.sin_cos();
        let mut p = self.clone();
        for i in 0..p.y.len() {
            let (y, z) = (self.y[i], self.z[i]);
            p.y[i] = y * c - z * s;
            p.z[i] = y * s + z * c;
        }
        p
    }

    /// Index of the anchor point used to extract the contact branch: a rail's top (smallest z),
    /// a wheel's flange tip (largest z). Ties go to the first.
    pub fn anchor(&self) -> usize {
        let mut best = 0;
        for i in 1..self.z.len() {
            let better = match self.kind {
                ProfileKind::Rail => self.z[i] < self.z[best],
                ProfileKind::Wheel => self.z[i] > self.z[best],
            };
            if better {
                best = i;
            }
        }
        best
    }
}

pub(crate) fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// First pair of non-adjacent segments (i, j), i < j, of the polyline that intersect.
///
/// Segments are sorted by their smallest y and swept, so typical profiles cost O(n log n).
fn self_intersection(y: &[f64], z: &[f64]) -> Option<(usize, usize)> {
    let n = y.len();
    if n < 4 {
        return None;
    }
    let mut segs: Vec<(f64, f64, usize)> = (0..n - 1)
        .map(|i| (y[i].min(y[i + 1]), y[i].max(y[i + 1]), i))
        .collect();
    segs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut found: Option<(usize, usize)> = None;
    let mut active: Vec<(f64, usize)> = Vec::new();
    for &(lo, hi, i) in &segs {
        active.retain(|&(h, _)| h >= lo);
        for &(_, j) in &active {
            if i.abs_diff(j) > 1 && segments_cross(y, z, i, j) {
                let pair = (i.min(j), i.max(j));
                if found.is_none_or(|f| pair < f) {
                    found = Some(pair);
                }
            }
        }
        active.push((hi, i));
    }
    found
}

fn segments_cross(y: &[f64], z: &[f64], i: usize, j: usize) -> bool {
    let (ax, ay, bx, by) = (y[i], z[i], y[i + 1], z[i + 1]);
    let (cx, cy, dx, dy) = (y[j], z[j], y[j + 1], z[j + 1]);
    let orient = |px: f64, py: f64, qx: f64, qy: f64, rx: f64, ry: f64| {
        (qx - px) * (ry - py) - (qy - py) * (rx - px)
    };
    let d1 = orient(cx, cy, dx, dy, ax, ay);
    let d2 = orient(cx, cy, dx, dy, bx, by);
    let d3 = orient(ax, ay, bx, by, cx, cy);
    let d4 = orient(ax, ay, bx, by, dx, dy);
    // Proper crossings only: touching end points of a noisy measurement are not rejected.
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_ish() -> (Vec<f64>, Vec<f64>) {
        (vec![0.0, 0.01, 0.02, 0.03], vec![0.0, 0.001, 0.0, 0.001])
    }

    #[test]
    fn accepts_simple_and_rejects_malformed() {
        let (y, z) = square_ish();
        assert!(Profile::new(ProfileKind::Rail, "t", y.clone(), z.clone(), None).is_ok());
        let mut yn = y.clone();
        yn[2] = f64::NAN;
        let e = Profile::new(
            ProfileKind::Rail,
            "t",
            yn,
            z.clone(),
            Some(vec![5, 6, 7, 8]),
        )
        .unwrap_err();
        assert!(e.to_string().contains("point 3 (line 7)"), "{e}");
        let e = Profile::new(
            ProfileKind::Rail,
            "t",
            y[..3].to_vec(),
            z[..3].to_vec(),
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("at least 4"), "{e}");
        let big: Vec<f64> = y.iter().map(|v| v * 1000.0).collect();
        let e = Profile::new(ProfileKind::Rail, "t", big, z.clone(), None).unwrap_err();
        assert!(e.to_string().contains("unit"), "{e}");
        let mut yd = y.clone();
        yd[2] = yd[1];
        let mut zd = z.clone();
        zd[2] = zd[1];
        let e = Profile::new(ProfileKind::Rail, "t", yd, zd, None).unwrap_err();
        assert!(e.to_string().contains("point 3 duplicates"), "{e}");
        // a bow tie crosses itself
        let e = Profile::new(
            ProfileKind::Rail,
            "t",
            vec![0.0, 0.01, 0.01, 0.0, 0.005],
            vec![0.0, 0.01, 0.0, 0.01, 0.02],
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("crosses"), "{e}");
    }

    #[test]
    fn function_of_y_check_names_the_point() {
        let p = Profile::new(
            ProfileKind::Rail,
            "t",
            vec![0.0, 0.01, 0.009, 0.03],
            vec![0.0, 0.001, 0.004, 0.001],
            None,
        )
        .unwrap();
        let e = p.require_function_of_y().unwrap_err();
        assert!(e.to_string().contains("point 3"), "{e}");
    }

    #[test]
    fn mirror_and_rotate_are_inverses() {
        let (y, z) = square_ish();
        let p = Profile::new(ProfileKind::Rail, "t", y, z, None).unwrap();
        let q = p.mirrored_y().mirrored_y();
        assert_eq!(p.y, q.y);
        let r = p.rotated(0.025).rotated(-0.025);
        for i in 0..p.len() {
            assert!((r.y[i] - p.y[i]).abs() < 1e-15 && (r.z[i] - p.z[i]).abs() < 1e-15);
        }
    }
}
