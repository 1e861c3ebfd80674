//! Rigid wheel/rail contact geometry of a wheelset on a track (the report's WHRAIL / WHRAILA,
//! Law & Cooperrider 1981, ch. 2): contact search, constraint functions vs lateral displacement,
//! and their quasi-linear descriptions ([`quasilinear`]).
//!
//! # Frames (docs/conventions.md)
//!
//! Track: y right, z down. Each profile is canonical (y to its field side, z down, see
//! [`crate::profile`]); the right wheel and rail use it as is, the left ones its mirror image.
//!
//! - Rails: an upright rail is first inclined towards the track centre by the cant c (the right
//!   rail is rotated by −c, see [`Profile::rotated`]); a profile with [`Profile::canted`] is used
//!   as is. Its *gauge point* is the most track-centre-side point not deeper than
//!   `gauge_height` below the rail's top; the rails are placed so that the gauge points lie at
//!   y = ±gauge/2.
//! - Wheels: the flange backs lie at ±flange_back_distance/2 in the wheelset frame; a point
//!   (y_w, z_w) of the right wheel profile is at Y = b + y_w, Z = r0 + z_w below the axle
//!   (b = flange_back_distance/2 − y_fb), the left one at Y = −(b + y_w).
//! - Wheelset pose: lateral displacement y, roll φ (positive lowers the right side), vertical
//!   position z_c of the axle: a wheel point is at y_t = y + Y cos φ − Z sin φ,
//!   z_t = z_c + Y sin φ + Z cos φ.
//!
//! # Contact search (rigid, minimum vertical gap)
//!
//! For a pose with z_c = 0 the vertical gap on one side is g(y_w) = z_rail(y_t) − z_t(y_w),
//! evaluated at the nodes of the tabulated wheel. Its minimum is found by a coarse scan (every
//! `coarse_stride` nodes over the part of the wheel that lies above the rail), a descent to the
//! nodal minimum in every basin whose coarse gap is within the coarse sampling error of the
//! lowest, and a parabolic refinement; the lowest refined basin is the contact and the lowest
//! one at least `two_point_separation` away, if its gap is within `two_point_tolerance`, a second
//! contact. The roll φ is the root of F(φ) = g_R(φ) − g_L(φ) (secant steps to a bracket, then
//! Illinois regula falsi, to 1e-13 m). During that iteration only windows around the candidate
//! basins are searched (carried over from the previous table row); the result is then verified by
//! the full search on both wheels, and the iteration is repeated with full searches if they differ.
//! Then z_c = g so that both wheels touch. When F jumps over zero (a contact jump), the root is the
//! jump itself: there the side that jumps has two contacts with equal gap (two-point contact).
//!
//! Contact angle δ = atan(−dz_rail/dy_rail) in the canonical coordinates of that rail (positive
//! when the normal force on the wheel points towards the track centre, on both sides). Rolling
//! radius r = r0 + z_w at the wheel contact point.
//!
//! # Classical kinematics (option)
//!
//! With [`SearchOptions::classical_kinematics`] the pose uses the small-angle constraint relations
//! of the classical literature (e.g. Wickens; Law & Cooperrider's linear analyses): y_t = y + Y,
//! z_t = z_c + Y·φ + Z, i.e. the roll lifts and lowers the wheels but does not move their points
//! laterally. The exact rotation (default) moves both wheel contacts by ≈ r·φ in the same
//! direction; for a cone of taper λ on knife-edge rails at ±l that gives
//! Δr = 2λy/(1 − λr/l) instead of the classical Δr = 2λy (the roll φ = −Δr/(2l) shifts the
//! right wheel's contact by −r·φ = rΔr/(2l) outwards and the left one's inwards: Δr = 2λ(y + rΔr/(2l))).
//!
//! # Yaw
//!
//! A yawed wheelset ([`Geometry::with_yaw`], ψ positive turns the front to the right) touches the
//! rail off the vertical plane of its axle. A wheel circle of radius R at lateral arm A is
//! parametrised by the angle θ from its lowest point (x = R sin θ ahead of the axle, vertical
//! arm R cos θ); with the roll applied in the wheelset's y–z plane and then the yaw about the
//! vertical, its points lie at y_t = y + R sin θ sin ψ + (A·c_lat − σR cos θ·s_lat) cos ψ. The gap of
//! the circle is minimised over θ (dg/dθ = 0: tan θ = −σ z_r′ sin ψ / (c_vert + σ z_r′ s_lat cos ψ),
//! a fixed-point iteration on the rail slope z_r′ at the moving point), and then over the circles
//! as without yaw. For a cone (taper tan δ) on any prismatic rail at zero roll this is exactly the
//! condition that the cone's surface normal has no component along the track,
//! sin θ = tan δ·tan ψ: the contact leads the axle by x = R tan δ tan ψ on the right wheel and
//! trails by as much on the left (tested). The effect on Δr, δ and the roll is of second order
//! in ψ, as the report says.

// `!(a > b)` is deliberate: it also rejects NaN; index loops mirror the matrix formulas; exact
// float comparisons here test for a stalled iteration or an exact table end.
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop,
    clippy::float_cmp
)]

pub mod elastic;
pub mod quasilinear;
mod sampled;

pub use elastic::{ElasticContact, ElasticOptions, ElasticState};
pub use sampled::{SampledProfile, DEFAULT_STEP, MAX_SLOPE_ANGLE, NOISE_BACKTRACK};

use crate::error::{ContactError, Result};
use crate::profile::spline::Smoothing;
use crate::profile::{Profile, ProfileKind};

/// Track and wheelset dimensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    /// Gauge between the gauge points \[m\] (1.435).
    pub gauge: f64,
    /// Depth of the gauge points below the top of rail \[m\] (0.014 in Europe, 0.015875 in North America).
    pub gauge_height: f64,
    /// Rail inclination towards the track centre \[rad\] (atan(1/40) ≈ 0.025; 0 for canted profiles).
    pub cant: f64,
    /// Distance between the wheels' flange backs \[m\] (1.360).
    pub flange_back_distance: f64,
    /// Nominal rolling radius r0 \[m\] (0.46): radius at wheel-profile z = 0.
    pub nominal_radius: f64,
}

impl Default for Track {
    fn default() -> Self {
        Track {
            gauge: 1.435,
            gauge_height: 0.014,
            cant: (1.0f64 / 40.0).atan(),
            flange_back_distance: 1.360,
            nominal_radius: 0.46,
        }
    }
}

/// Options of the contact search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Smoothing of all four profiles.
    pub smoothing: Smoothing,
    /// Lateral grid step of the tabulated profiles \[m\].
    pub step: f64,
    /// Scan stride of the coarse search (in grid steps).
    pub coarse_stride: usize,
    /// Two local gap minima on one wheel closer than this to each other in gap \[m\] count as two
    /// contacts (10 µm, the order of the elastic approach).
    pub two_point_tolerance: f64,
    /// Minimum lateral separation of two contacts on one wheel \[m\].
    pub two_point_separation: f64,
    /// A change of the wheel contact position between consecutive table rows larger than this \[m\]
    /// is reported as a contact jump.
    pub jump_threshold: f64,
    /// Classical small-angle constraint kinematics (see the module docs): the wheelset roll moves
    /// the wheel points vertically (z = Y·φ + Z) but not laterally. Off by default (exact
    /// rotation); with it a cone on a knife-edge rail has Δr = 2·taper·y exactly.
    pub classical_kinematics: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            smoothing: Smoothing::default(),
            step: DEFAULT_STEP,
            coarse_stride: 16,
            two_point_tolerance: 1e-5,
            two_point_separation: 3e-3,
            jump_threshold: 2e-3,
            classical_kinematics: false,
        }
    }
}

/// One wheel's contact at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SideContact {
    /// Contact position on the wheel, canonical wheel-profile coordinates \[m\].
    pub wheel_y: f64,
    /// Wheel-profile z at the contact \[m\] (rolling radius = r0 + wheel_z).
    pub wheel_z: f64,
    /// Contact position on the rail, the rail profile's own (input, canonical) coordinates \[m\].
    pub rail_y: f64,
    /// Rail-profile z at the contact, own coordinates \[m\].
    pub rail_z: f64,
    /// Contact height: depth of the contact below the track's rail-top reference, measured along the
    /// track vertical \[m\].
    pub rail_height: f64,
    /// Lateral position of the contact in the track frame \[m\].
    pub track_y: f64,
    /// Rolling radius \[m\].
    pub radius: f64,
    /// Contact angle δ \[rad\] (docs/conventions.md).
    pub angle: f64,
    /// Wheel lateral (profile) curvature at the contact \[1/m\], Hertz sign (convex > 0).
    pub wheel_curvature_lateral: f64,
    /// Wheel rolling-direction curvature cos δ / r \[1/m\].
    pub wheel_curvature_rolling: f64,
    /// Rail lateral (profile) curvature at the contact \[1/m\], Hertz sign.
    pub rail_curvature_lateral: f64,
    /// Number of contacts on this wheel (1, or 2 for tread + flange).
    pub n_contacts: u32,
    /// Position on the wheel of the second contact when `n_contacts` = 2 \[m\] (else NaN).
    pub second_wheel_y: f64,
    /// Longitudinal position of the contact on the wheel, ahead of the axle in the wheelset frame
    /// \[m\] (0 without yaw; ≈ r·tan δ·tan ψ on the right wheel, see the module docs).
    pub wheel_x: f64,
    /// Longitudinal position of the contact in the track frame, relative to the wheelset centre \[m\].
    pub track_x: f64,
}

/// The wheelset's state at one lateral displacement.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactState {
    /// Lateral displacement \[m\].
    pub y: f64,
    /// Roll angle φ \[rad\] (positive lowers the right side).
    pub roll: f64,
    /// Axle-centre vertical position z_c \[m\] (down) at which both wheels touch.
    pub z_axle: f64,
    /// Left wheel.
    pub left: SideContact,
    /// Right wheel.
    pub right: SideContact,
}

struct Side {
    wheel: SampledProfile,
    rail: SampledProfile,
    /// Y = b + y_w.
    b: f64,
    /// y_r = σ·y_t − a.
    a: f64,
    /// Rail rotation applied (to map back to its own coordinates) \[rad\].
    rail_rot: f64,
    /// Smallest and largest wheel-profile z of the sampled wheel \[m\].
    wheel_z_range: (f64, f64),
    /// Per wheel node: lateral arm b + y_w and vertical arm r0 + z_w \[m\] (hot path).
    arms: Vec<(f64, f64)>,
    sign: f64,
}

/// Candidate windows (left, right) of a solved position, used to start the next one.
type Hint = (Vec<(usize, usize)>, Vec<(usize, usize)>);

/// A prepared wheelset on a track: four sampled profiles and their placement.
pub struct Geometry {
    left: Side,
    right: Side,
    track: Track,
    opts: SearchOptions,
    /// Reference axle height at y = 0 \[m\].
    z0: f64,
    /// Wheelset yaw ψ \[rad\] (docs/conventions.md: positive turns the front to the right).
    yaw: f64,
    /// sin ψ, cos ψ.
    yaw_sin_cos: (f64, f64),
}

/// Trigonometry of one pose: a wheelset point at lateral arm Y and vertical arm Z (at θ = 0) lies
/// at y' = Y·c_lat − Z·s_lat, z = Y·s_vert + Z·c_vert before the yaw (exact: cos φ, sin φ, sin φ,
/// cos φ; classical: 1, 0, φ, 1).
#[derive(Debug, Clone, Copy)]
struct Trig {
    c_lat: f64,
    s_lat: f64,
    s_vert: f64,
    c_vert: f64,
    /// sin ψ, cos ψ.
    syaw: f64,
    cyaw: f64,
}

/// Largest wheelset yaw accepted \[rad\].
pub const MAX_YAW: f64 = 0.1;

/// Gauge point of a track-aligned rail: most centre-side point (smallest y) not deeper than
/// `depth` below the rail's top, interpolated on the segment that crosses that depth.
fn gauge_point(p: &Profile, depth: f64) -> Result<f64> {
    let top = p.z.iter().cloned().fold(f64::INFINITY, f64::min);
    let lim = top + depth;
    let mut best = f64::INFINITY;
    for i in 0..p.len() {
        if p.z[i] <= lim {
            best = best.min(p.y[i]);
        }
        if i + 1 < p.len() {
            let (z0, z1) = (p.z[i], p.z[i + 1]);
            if (z0 - lim) * (z1 - lim) < 0.0 {
                let t = (lim - z0) / (z1 - z0);
                best = best.min(p.y[i] + t * (p.y[i + 1] - p.y[i]));
            }
        }
    }
    if !best.is_finite() {
        return Err(ContactError::InvalidProfile(format!(
            "rail '{}': no gauge point",
            p.name
        )));
    }
    let (ymin, _) = crate::profile::min_max(&p.y);
    if (best - ymin) < 1e-9 && p.z.iter().all(|&z| z <= lim) {
        return Err(ContactError::InvalidProfile(format!(
            "rail '{}' does not reach {:.1} mm below its top on the gauge side: no gauge point",
            p.name,
            depth * 1e3
        )));
    }
    Ok(best)
}

/// Candidate minima whose coarse gap is within this of the smallest are searched during the
/// roll iteration \[m\].
const WINDOW_MARGIN: f64 = 2e-5;

/// Largest error of a coarse-scan gap against the refined minimum of its basin that the search
/// allows for when choosing basins to refine \[m\] (≈ ½·κ·(stride·step)² for relative curvatures
/// up to 150 1/m).
const COARSE_ERROR: f64 = 5e-5;

/// The roll iteration stops when the two wheels' gaps agree to this \[m\] (1e-13 m).
const ROLL_TOLERANCE: f64 = 1e-13;

/// Walk from node `start` downhill on the gap to a local minimum of the nodal gaps: returns the node,
/// its gap and the gaps of its two neighbours (INF beyond the ends).
fn descend(gap: &dyn Fn(usize) -> f64, start: usize, n: usize) -> (usize, f64, f64, f64) {
    let at = |i: isize| {
        if i < 0 || i as usize >= n {
            f64::INFINITY
        } else {
            gap(i as usize)
        }
    };
    let mut j = start as isize;
    let mut g = at(j);
    let mut gm = at(j - 1);
    let mut gp = at(j + 1);
    if gm < g {
        while gm < g {
            j -= 1;
            gp = g;
            g = gm;
            gm = at(j - 1);
        }
    } else {
        while gp < g {
            j += 1;
            gm = g;
            g = gp;
            gp = at(j + 1);
        }
    }
    (j as usize, g, gm, gp)
}

fn no_overlap(y: f64, roll: f64) -> ContactError {
    ContactError::ContactNotFound(format!(
        "no wheel/rail overlap at y = {y} m, roll = {roll} rad: the wheels have left the rails"
    ))
}

fn check_positive(name: &'static str, v: f64) -> Result<f64> {
    crate::error::positive(name, v)
}

impl Geometry {
    /// Prepare a wheelset with `wheel_left/right` on `rail_left/right` (all canonical profiles).
    /// The flange-back position of each wheel is its [`Profile::flange_back`] or else its smallest y.
    pub fn new(
        wheel_left: &Profile,
        wheel_right: &Profile,
        rail_left: &Profile,
        rail_right: &Profile,
        track: &Track,
        opts: &SearchOptions,
    ) -> Result<Geometry> {
        check_positive("gauge", track.gauge)?;
        check_positive("gauge_height", track.gauge_height)?;
        check_positive("flange_back_distance", track.flange_back_distance)?;
        check_positive("nominal_radius", track.nominal_radius)?;
        crate::error::finite("cant", track.cant)?;
        if track.cant.abs() > 0.2 {
            return Err(ContactError::InvalidInput {
                name: "cant",
                value: track.cant,
                reason: "rail inclination must be within ±0.2 rad",
            });
        }
        if track.flange_back_distance >= track.gauge {
            return Err(ContactError::InvalidInput {
                name: "flange_back_distance",
                value: track.flange_back_distance,
                reason: "must be smaller than the gauge",
            });
        }
        if opts.coarse_stride == 0 {
            return Err(ContactError::InvalidInput {
                name: "coarse_stride",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        for (p, k, what) in [
            (wheel_left, ProfileKind::Wheel, "wheel_left"),
            (wheel_right, ProfileKind::Wheel, "wheel_right"),
            (rail_left, ProfileKind::Rail, "rail_left"),
            (rail_right, ProfileKind::Rail, "rail_right"),
        ] {
            if p.kind != k {
                return Err(ContactError::InvalidProfile(format!(
                    "{what} '{}' is a {} profile",
                    p.name,
                    p.kind.name()
                )));
            }
        }
        let side = |w: &Profile, r: &Profile, sign: f64, reuse: Option<&Side>| -> Result<Side> {
            let rot = if r.canted { 0.0 } else { -track.cant };
            let aligned = if rot != 0.0 {
                r.rotated(rot)
            } else {
                r.clone()
            };
            let yg = gauge_point(&aligned, track.gauge_height)?;
            let yfb = w
                .flange_back
                .unwrap_or_else(|| crate::profile::min_max(&w.y).0);
            // identical left and right profiles are prepared once
            let wheel = match reuse {
                Some(o) if wheel_left == wheel_right => o.wheel.clone(),
                _ => SampledProfile::new(w, &opts.smoothing, opts.step)?,
            };
            let rail = match reuse {
                Some(o) if rail_left == rail_right => o.rail.clone(),
                _ => SampledProfile::new(&aligned, &opts.smoothing, opts.step)?,
            };
            let wheel_z_range = crate::profile::min_max(&wheel.z);
            let b = 0.5 * track.flange_back_distance - yfb;
            let arms = (0..wheel.z.len())
                .map(|i| (b + wheel.node(i), track.nominal_radius + wheel.z[i]))
                .collect();
            Ok(Side {
                wheel_z_range,
                arms,
                wheel,
                rail,
                b: 0.5 * track.flange_back_distance - yfb,
                a: 0.5 * track.gauge - yg,
                rail_rot: rot,
                sign,
            })
        };
        let left = side(wheel_left, rail_left, -1.0, None)?;
        let right = side(wheel_right, rail_right, 1.0, Some(&left))?;
        let mut g = Geometry {
            left,
            right,
            track: *track,
            opts: *opts,
            z0: 0.0,
            yaw: 0.0,
            yaw_sin_cos: (0.0, 1.0),
        };
        let c = g.solve(0.0, 0.0)?;
        g.z0 = c.z_axle;
        Ok(g)
    }

    /// The track data.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The search options.
    pub fn options(&self) -> &SearchOptions {
        &self.opts
    }

    /// Placement of the profiles: (a_left, a_right, b_left, b_right, rail rotation left, right)
    /// [m, m, m, m, rad, rad]: a rail point y_r lies at track y = ±(a + y_r), a wheel point y_w at
    /// wheelset Y = ±(b + y_w), and upright rails were rotated by the given angle (see the module
    /// docs).
    pub fn placement(&self) -> [f64; 6] {
        [
            self.left.a,
            self.right.a,
            self.left.b,
            self.right.b,
            self.left.rail_rot,
            self.right.rail_rot,
        ]
    }

    /// The same wheelset yawed by ψ \[rad\] (|ψ| ≤ [`MAX_YAW`]; docs/conventions.md: positive turns
    /// the front to the right); the reference height of the rise is taken at y = 0 with that yaw.
    pub fn with_yaw(mut self, yaw: f64) -> Result<Geometry> {
        crate::error::finite("yaw", yaw)?;
        if yaw.abs() > MAX_YAW {
            return Err(ContactError::InvalidInput {
                name: "yaw",
                value: yaw,
                reason: "wheelset yaw must be within ±0.1 rad",
            });
        }
        self.yaw = yaw;
        self.yaw_sin_cos = yaw.sin_cos();
        let c = self.solve(0.0, 0.0)?;
        self.z0 = c.z_axle;
        Ok(self)
    }

    /// The wheelset yaw ψ \[rad\].
    pub fn yaw(&self) -> f64 {
        self.yaw
    }

    #[inline]
    fn trig(&self, roll: f64) -> Trig {
        let (syaw, cyaw) = self.yaw_sin_cos;
        if self.opts.classical_kinematics {
            Trig {
                c_lat: 1.0,
                s_lat: 0.0,
                s_vert: roll,
                c_vert: 1.0,
                syaw,
                cyaw,
            }
        } else {
            let (sn, cs) = roll.sin_cos();
            Trig {
                c_lat: cs,
                s_lat: sn,
                s_vert: sn,
                c_vert: cs,
                syaw,
                cyaw,
            }
        }
    }

    /// A wheel circle (lateral arm `arm` = b + y_w, radius `zarm`) of side `s` at lateral
    /// displacement y (z_c = 0): the point of the circle with the smallest vertical gap to the
    /// rail, at angle θ ahead of the lowest point. Returns (rail-frame y, gap, θ) or None off the
    /// rail. Without yaw θ = 0; with yaw θ solves dg/dθ = 0, i.e.
    /// tan θ = −σ z_r′ sin ψ / (c_vert + σ z_r′ s_lat cos ψ) (fixed-point iteration).
    #[inline]
    fn circle_gap(
        &self,
        s: &Side,
        y: f64,
        t: &Trig,
        arm: f64,
        zarm: f64,
    ) -> Option<(f64, f64, f64)> {
        let q = s.sign * y - s.a;
        if self.yaw == 0.0 {
            let yr = q + arm * t.c_lat - zarm * s.sign * t.s_lat;
            let zt = arm * s.sign * t.s_vert + zarm * t.c_vert;
            return s.rail.eval_z(yr).map(|zr| (yr, zr - zt, 0.0));
        }
        let mut theta = 0.0f64;
        let mut out = None;
        for _ in 0..4 {
            let (st, ct) = theta.sin_cos();
            let zd = zarm * ct;
            let x = zarm * st;
            let ylat = arm * t.c_lat - s.sign * zd * t.s_lat;
            let yr = q + s.sign * x * t.syaw + ylat * t.cyaw;
            let zt = arm * s.sign * t.s_vert + zd * t.c_vert;
            let (zr, dz) = s.rail.eval(yr)?;
            out = Some((yr, zr - zt, theta));
            let next = (-s.sign * dz * t.syaw).atan2(t.c_vert + s.sign * dz * t.s_lat * t.cyaw);
            if (next - theta).abs() < 1e-13 {
                break;
            }
            theta = next;
        }
        out
    }

    /// Vertical gap between wheel and rail at every wheel-profile grid node for a solved state
    /// (`right` selects the wheel): (wheel-profile y \[m\], gap \[m\], rail-profile y in the
    /// track-aligned rail frame \[m\]); gap = +inf where the wheel is not over the rail.
    pub fn gap_profile(&self, state: &ContactState, right: bool) -> Vec<(f64, f64, f64)> {
        let s = if right { &self.right } else { &self.left };
        let t = self.trig(state.roll);
        (0..s.wheel.z.len())
            .map(|i| {
                let yw = s.wheel.node(i);
                let (arm, zarm) = s.arms[i];
                match self.circle_gap(s, state.y, &t, arm, zarm) {
                    Some((yr, g, _)) => (yw, g - state.z_axle, yr),
                    None => (yw, f64::INFINITY, f64::NAN),
                }
            })
            .collect()
    }

    /// Axle height at y = 0 \[m\] (reference of the rise).
    pub fn z_reference(&self) -> f64 {
        self.z0
    }

    /// Minimum vertical gap of one side for a pose (z_c = 0): (gap, wheel y, second-min gap and y).
    /// Wheel node range that can lie over the rail at this pose (with a margin of one stride).
    fn scan_range(&self, s: &Side, y: f64, roll: f64, stride: usize) -> (usize, usize) {
        let w = &s.wheel;
        let n = w.z.len();
        let (ra, rb) = s.rail.range();
        let (zlo, zhi) = s.wheel_z_range;
        let t = self.trig(roll);
        let r0 = self.track.nominal_radius;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for yr in [ra, rb] {
            for zb in [r0 + zlo, r0 + zhi] {
                let yw = ((yr + s.a - s.sign * y) / t.cyaw + s.sign * zb * t.s_lat) / t.c_lat - s.b;
                lo = lo.min(yw);
                hi = hi.max(yw);
            }
        }
        let i0 = ((lo - w.y0) / w.step).floor() - stride as f64;
        let i1 = ((hi - w.y0) / w.step).ceil() + stride as f64;
        if !(i0.is_finite() && i1.is_finite()) {
            return (0, n - 1);
        }
        let i0 = i0.clamp(0.0, (n - 1) as f64) as usize;
        let i1 = i1.clamp(0.0, (n - 1) as f64) as usize;
        (i0, i1.max(i0))
    }

    fn side_gap(&self, s: &Side, y: f64, roll: f64) -> Option<(f64, f64, f64, f64)> {
        self.side_gap_windows(s, y, roll).map(|v| v.0)
    }

    /// Full search of one side: (gap, wheel y, second gap, second wheel y) and the candidate
    /// windows for the next iteration or position.
    #[allow(clippy::type_complexity)]
    fn side_gap_windows(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
    ) -> Option<((f64, f64, f64, f64), Vec<(usize, usize)>)> {
        let t = self.trig(roll);
        if self.yaw != 0.0 {
            let gap_at = |i: usize| -> f64 {
                let (arm, zarm) = s.arms[i];
                self.circle_gap(s, y, &t, arm, zarm)
                    .map_or(f64::INFINITY, |v| v.1)
            };
            return self.side_gap_search(s, y, roll, gap_at);
        }
        // y_r = σ·y_t − a = (σy − a) + A·c_lat − σ·Z·s_lat, z_t = σ·A·s_vert + Z·c_vert (no yaw)
        let q = s.sign * y - s.a;
        let (cl, ssl, ssv, cv) = (t.c_lat, s.sign * t.s_lat, s.sign * t.s_vert, t.c_vert);
        let gap_at = |i: usize| -> f64 {
            let (arm, zarm) = s.arms[i];
            let yr = q + arm * cl - zarm * ssl;
            let zt = arm * ssv + zarm * cv;
            match s.rail.eval_z(yr) {
                Some(zr) => zr - zt,
                None => f64::INFINITY,
            }
        };
        self.side_gap_search(s, y, roll, gap_at)
    }

    /// The body of [`Geometry::side_gap_windows`] for a nodal gap function.
    #[allow(clippy::type_complexity)]
    fn side_gap_search<F: Fn(usize) -> f64>(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        gap_at: F,
    ) -> Option<((f64, f64, f64, f64), Vec<(usize, usize)>)> {
        let w = &s.wheel;
        let n = w.z.len();
        let stride = self.opts.coarse_stride.min(n / 4).max(1);
        // coarse scan with local minima, over the part of the wheel that can touch the rail
        let (i0, i1) = self.scan_range(s, y, roll, stride);
        let mut coarse: Vec<(f64, usize)> = Vec::with_capacity((i1 - i0) / stride + 2);
        let mut i = i0;
        while i <= i1 {
            coarse.push((gap_at(i), i));
            i += stride;
        }
        let mut best = 0;
        for k in 1..coarse.len() {
            if coarse[k].0 < coarse[best].0 {
                best = k;
            }
        }
        if !coarse[best].0.is_finite() {
            return None;
        }
        let refine = |k: usize| -> (f64, f64) {
            let (bj, bg, gm, gp) = descend(&gap_at, coarse[k].1, n);
            if bj > 0 && bj + 1 < n {
                let den = gm - 2.0 * bg + gp;
                if gm.is_finite() && gp.is_finite() && den > 0.0 {
                    let t = (0.5 * (gm - gp) / den).clamp(-0.5, 0.5);
                    let yw = w.node(bj) + t * w.step;
                    let gv = self.gap_continuous(s, y, roll, yw);
                    if gv.is_finite() && gv <= bg {
                        return (gv, yw);
                    }
                }
            }
            (bg, w.node(bj))
        };
        // refine every basin whose coarse gap is within the coarse sampling error of the best
        // one: the lowest refined minimum is the contact, the lowest one far enough from it a
        // second contact candidate
        let is_local_min = |k: usize| {
            (k == 0 || coarse[k].0 <= coarse[k - 1].0)
                && (k + 1 == coarse.len() || coarse[k].0 <= coarse[k + 1].0)
                && coarse[k].0.is_finite()
        };
        let lim = coarse[best].0 + self.opts.two_point_tolerance + COARSE_ERROR;
        let mut refined: Vec<(f64, f64)> = Vec::with_capacity(4);
        for k in 0..coarse.len() {
            if k == best || (is_local_min(k) && coarse[k].0 < lim) {
                refined.push(refine(k));
            }
        }
        let (g1, y1) =
            refined.iter().copied().fold(
                (f64::INFINITY, f64::NAN),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        let second = refined
            .iter()
            .copied()
            .filter(|r| (r.1 - y1).abs() >= self.opts.two_point_separation)
            .fold(
                (f64::INFINITY, f64::NAN),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        let mut wins = Vec::new();
        let j = (((y1 - w.y0) / w.step).round().max(0.0) as usize).min(n - 1);
        let half = (stride / 2).max(2);
        wins.push((j.saturating_sub(half), (j + half).min(n - 1)));
        for k in 0..coarse.len() {
            if k != best && is_local_min(k) && coarse[k].0 <= coarse[best].0 + WINDOW_MARGIN {
                let c = coarse[k].1;
                wins.push((c.saturating_sub(stride), (c + stride).min(n - 1)));
            }
        }
        Some(((g1, y1, second.0, second.1), wins))
    }

    fn gap_continuous(&self, s: &Side, y: f64, roll: f64, yw: f64) -> f64 {
        let Some((zw, _)) = s.wheel.eval(yw) else {
            return f64::INFINITY;
        };
        let t = self.trig(roll);
        self.circle_gap(s, y, &t, s.b + yw, self.track.nominal_radius + zw)
            .map_or(f64::INFINITY, |v| v.1)
    }

    fn balance(&self, y: f64, roll: f64) -> Result<f64> {
        let l = self.side_gap(&self.left, y, roll);
        let r = self.side_gap(&self.right, y, roll);
        match (l, r) {
            (Some(l), Some(r)) => Ok(r.0 - l.0),
            _ => Err(no_overlap(y, roll)),
        }
    }

    /// Fine-node windows around every coarse local minimum whose gap is within
    /// [`WINDOW_MARGIN`] of the smallest: where the minimum can be while the roll changes by the
    /// small amounts of one position's iteration (verified by a full search afterwards).
    fn windows(&self, s: &Side, y: f64, roll: f64) -> Option<Vec<(usize, usize)>> {
        self.side_gap_windows(s, y, roll).map(|v| v.1)
    }

    /// Minimum gap over the windows (fine scan, then a parabolic refinement).
    fn window_gap(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        wins: &[(usize, usize)],
    ) -> Option<(f64, f64)> {
        let t = self.trig(roll);
        if self.yaw != 0.0 {
            let gap = |i: usize| -> f64 {
                let (arm, zarm) = s.arms[i];
                self.circle_gap(s, y, &t, arm, zarm)
                    .map_or(f64::INFINITY, |v| v.1)
            };
            return self.window_search(s, y, roll, wins, gap);
        }
        let q = s.sign * y - s.a;
        let (cl, ssl, ssv, cv) = (t.c_lat, s.sign * t.s_lat, s.sign * t.s_vert, t.c_vert);
        let gap = |i: usize| {
            let (arm, zarm) = s.arms[i];
            let yr = q + arm * cl - zarm * ssl;
            let zt = arm * ssv + zarm * cv;
            match s.rail.eval_z(yr) {
                Some(zr) => zr - zt,
                None => f64::INFINITY,
            }
        };
        self.window_search(s, y, roll, wins, gap)
    }

    /// The body of [`Geometry::window_gap`] for a nodal gap function.
    fn window_search<F: Fn(usize) -> f64>(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        wins: &[(usize, usize)],
        gap: F,
    ) -> Option<(f64, f64)> {
        let w = &s.wheel;
        let n = w.z.len();
        let (mut bg, mut bj, mut bm, mut bp) =
            (f64::INFINITY, usize::MAX, f64::INFINITY, f64::INFINITY);
        for &(lo, hi) in wins {
            let (j, g, gm, gp) = descend(&gap, (lo + hi) / 2, n);
            if g < bg {
                (bg, bj, bm, bp) = (g, j, gm, gp);
            }
        }
        if bj == usize::MAX || !bg.is_finite() {
            return None;
        }
        if bj > 0 && bj + 1 < n {
            let (gm, gp) = (bm, bp);
            let den = gm - 2.0 * bg + gp;
            if gm.is_finite() && gp.is_finite() && den > 0.0 {
                let t = (0.5 * (gm - gp) / den).clamp(-0.5, 0.5);
                let yw = w.node(bj) + t * w.step;
                let gv = self.gap_continuous(s, y, roll, yw);
                if gv.is_finite() && gv <= bg {
                    return Some((gv, yw));
                }
            }
        }
        Some((bg, w.node(bj)))
    }

    /// Root of the roll balance F(φ) = g_R − g_L from `guess`: bracket by secant steps, then
    /// Illinois regula falsi.
    fn roll_root(&self, f: &dyn Fn(f64) -> Result<f64>, guess: f64) -> Result<f64> {
        let slope_guess = -(self.left.b + self.right.b); // dF/dφ ≈ −(sum of the lateral arms)
        let mut a = guess;
        let mut fa = f(a)?;
        let fa0 = fa;
        if fa == 0.0 {
            return Ok(a);
        }
        let mut b = a - fa / slope_guess;
        if b == a {
            b = a + 1e-12;
        }
        let mut fb = f(b)?;
        if fb.abs() < ROLL_TOLERANCE {
            return Ok(b);
        }
        if fa * fb > 0.0 {
            // expand geometrically from the guess, first in the direction of the linear model
            // (secant extrapolation can run away where F is not monotone, at contact jumps), then
            // in the other; a pose where the wheels leave the rails ends that direction
            let h0 = (b - a).abs().max(1e-9);
            let dir0 = (b - a).signum();
            let mut found = None;
            'dirs: for dir in [dir0, -dir0] {
                let (mut pa, mut pfa) = (guess, fa0);
                let mut h = h0;
                while h <= 0.05 {
                    let c = guess + dir * h;
                    let fc = match f(c) {
                        Ok(v) => v,
                        Err(_) => break,
                    };
                    if fc.abs() < ROLL_TOLERANCE {
                        return Ok(c);
                    }
                    if fc * pfa < 0.0 {
                        found = Some((pa, pfa, c, fc));
                        break 'dirs;
                    }
                    pa = c;
                    pfa = fc;
                    h *= 2.0;
                }
            }
            match found {
                Some((pa, pfa, c, fc)) => {
                    a = pa;
                    fa = pfa;
                    b = c;
                    fb = fc;
                }
                None => {
                    return Err(ContactError::Convergence {
                        what: "wheelset roll bracket (no balance within ±0.05 rad of the guess)",
                        iterations: 2 * 26,
                        residual: fb.abs(),
                    })
                }
            }
        }
        for _ in 0..100 {
            if fb.abs() < ROLL_TOLERANCE || (b - a).abs() < 1e-14 {
                return Ok(b);
            }
            let c = b - fb * (b - a) / (fb - fa);
            let fc = f(c)?;
            if fc * fb < 0.0 {
                a = b;
                fa = fb;
            } else {
                fa *= 0.5;
            }
            b = c;
            fb = fc;
        }
        Ok(b)
    }

    /// The rigid contacts at lateral displacement `y` \[m\] with the roll prescribed \[rad\] (no roll
    /// balance): each wheel's contact is its own minimum vertical gap at that pose; `z_axle` is the
    /// mean of the two wheels' touching heights (they differ by the roll imbalance). For comparing
    /// contact positions at another tool's roll.
    pub fn solve_at_roll(&self, y: f64, roll: f64) -> Result<ContactState> {
        crate::error::finite("y", y)?;
        crate::error::finite("roll", roll)?;
        let l = self.side_gap(&self.left, y, roll);
        let r = self.side_gap(&self.right, y, roll);
        let (Some(sl), Some(sr)) = (l, r) else {
            return Err(no_overlap(y, roll));
        };
        let z_axle = 0.5 * (sl.0 + sr.0);
        Ok(ContactState {
            y,
            roll,
            z_axle,
            left: self.side_contact(&self.left, y, roll, z_axle, sl),
            right: self.side_contact(&self.right, y, roll, z_axle, sr),
        })
    }

    /// Solve the rigid contact at lateral displacement `y` \[m\], starting the roll iteration at
    /// `roll_guess` \[rad\].
    pub fn solve(&self, y: f64, roll_guess: f64) -> Result<ContactState> {
        self.solve_hinted(y, roll_guess, None).map(|v| v.0)
    }

    #[allow(clippy::type_complexity)]
    fn solve_hinted(
        &self,
        y: f64,
        roll_guess: f64,
        hint: Option<&Hint>,
    ) -> Result<(ContactState, Hint)> {
        crate::error::finite("y", y)?;
        let guess = if roll_guess.is_finite() {
            roll_guess.clamp(-0.3, 0.3)
        } else {
            0.0
        };
        // fast path: iterate on windows around the candidate minima (from the previous position
        // when given), then verify with full searches
        let (wl, wr) = match hint {
            Some(h) if !h.0.is_empty() && !h.1.is_empty() => (h.0.clone(), h.1.clone()),
            _ => (
                self.windows(&self.left, y, guess)
                    .ok_or_else(|| no_overlap(y, guess))?,
                self.windows(&self.right, y, guess)
                    .ok_or_else(|| no_overlap(y, guess))?,
            ),
        };
        // the last windowed evaluation (roll, left gap, right gap), to verify against full searches
        let last = std::cell::Cell::new((f64::NAN, f64::NAN, f64::NAN));
        let fast = |phi: f64| -> Result<f64> {
            match (
                self.window_gap(&self.left, y, phi, &wl),
                self.window_gap(&self.right, y, phi, &wr),
            ) {
                (Some(l), Some(r)) => {
                    last.set((phi, l.0, r.0));
                    Ok(r.0 - l.0)
                }
                _ => Err(no_overlap(y, phi)),
            }
        };
        let mut roll = match self.roll_root(&fast, guess) {
            Ok(r) => r,
            Err(_) => self.roll_root(&|phi| self.balance(y, phi), guess)?,
        };
        let full = |roll: f64| match (
            self.side_gap_windows(&self.left, y, roll),
            self.side_gap_windows(&self.right, y, roll),
        ) {
            (Some(l), Some(r)) => Ok((l, r)),
            _ => Err(no_overlap(y, roll)),
        };
        let ((mut sl, mut nwl), (mut sr, mut nwr)) = full(roll)?;
        let consistent = |roll: f64, sl: &(f64, f64, f64, f64), sr: &(f64, f64, f64, f64)| {
            let (phi, l, r) = if last.get().0 == roll {
                last.get()
            } else {
                match (
                    self.window_gap(&self.left, y, roll, &wl),
                    self.window_gap(&self.right, y, roll, &wr),
                ) {
                    (Some(l), Some(r)) => (roll, l.0, r.0),
                    _ => return false,
                }
            };
            phi == roll && (l - sl.0).abs() < 1e-12 && (r - sr.0).abs() < 1e-12
        };
        if !consistent(roll, &sl, &sr) {
            roll = self.roll_root(&|phi| self.balance(y, phi), roll)?;
            ((sl, nwl), (sr, nwr)) = full(roll)?;
        }
        let z_axle = 0.5 * (sl.0 + sr.0);
        let state = ContactState {
            y,
            roll,
            z_axle,
            left: self.side_contact(&self.left, y, roll, z_axle, sl),
            right: self.side_contact(&self.right, y, roll, z_axle, sr),
        };
        Ok((state, (nwl, nwr)))
    }

    fn side_contact(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        zc: f64,
        g: (f64, f64, f64, f64),
    ) -> SideContact {
        let t = self.trig(roll);
        let r0 = self.track.nominal_radius;
        let yw = g.1;
        let (zw, _) = s.wheel.eval(yw).unwrap_or((f64::NAN, f64::NAN));
        let zbig = r0 + zw;
        let (yr, theta) = self
            .circle_gap(s, y, &t, s.b + yw, zbig)
            .map_or((f64::NAN, 0.0), |v| (v.0, v.2));
        let yt = s.sign * (yr + s.a);
        let (zr, dzr) = s.rail.eval(yr).unwrap_or((f64::NAN, f64::NAN));
        let _ = zc;
        // longitudinal position: x = R sin θ on the wheel, rotated by the yaw into the track
        let wheel_x = zbig * theta.sin();
        let ylat = s.sign * (s.b + yw) * t.c_lat - zbig * theta.cos() * t.s_lat;
        let track_x = wheel_x * t.cyaw - ylat * t.syaw;
        // back to the rail's own coordinates (undo the cant rotation)
        let (rs, rc) = (-s.rail_rot).sin_cos();
        let own_y = yr * rc - zr * rs;
        let own_z = yr * rs + zr * rc;
        let angle = (-dzr).atan();
        let radius = r0 + zw;
        let two = g.2.is_finite() && g.2 - g.0 <= self.opts.two_point_tolerance;
        SideContact {
            wheel_y: yw,
            wheel_z: zw,
            rail_y: own_y,
            rail_z: own_z,
            rail_height: zr,
            track_y: yt,
            radius,
            angle,
            wheel_curvature_lateral: s.wheel.curvature(yw),
            wheel_curvature_rolling: angle.cos() / radius,
            rail_curvature_lateral: s.rail.curvature(yr),
            n_contacts: if two { 2 } else { 1 },
            second_wheel_y: if two { g.3 } else { f64::NAN },
            wheel_x,
            track_x,
        }
    }

    /// The constraint table at the lateral displacements `ys` \[m\] (any order; solved in the given
    /// order with the previous roll as the starting guess).
    pub fn table(&self, ys: &[f64]) -> Result<ConstraintTable> {
        let mut rows = Vec::with_capacity(ys.len());
        let mut guess = 0.0;
        let mut hint = None;
        for &y in ys {
            let (st, h) = self.solve_hinted(y, guess, hint.as_ref())?;
            guess = st.roll;
            hint = Some(h);
            rows.push(st);
        }
        Ok(ConstraintTable::from_states(
            rows,
            self.z0,
            self.track.nominal_radius,
            self.opts.jump_threshold,
        ))
    }

    /// The table on a uniform grid y_min, y_min + step, …, ≤ y_max \[m\].
    pub fn table_range(&self, y_min: f64, y_max: f64, step: f64) -> Result<ConstraintTable> {
        let ys = grid(y_min, y_max, step)?;
        // solve outwards from the position nearest 0 so that the roll guesses stay close
        let k0 = ys
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|v| v.0)
            .unwrap_or(0);
        let mut rows = vec![ContactState::default(); ys.len()];
        // roll guesses extrapolated linearly from the two previous positions
        let extrapolate = |rows: &[ContactState],
                           k: usize,
                           prev: Option<usize>,
                           prev2: Option<usize>| match (prev, prev2) {
            (Some(p), Some(q)) if (rows[p].y - rows[q].y).abs() > 0.0 => {
                rows[p].roll
                    + (ys[k] - rows[p].y) * (rows[p].roll - rows[q].roll) / (rows[p].y - rows[q].y)
            }
            (Some(p), _) => rows[p].roll,
            _ => 0.0,
        };
        for k in k0..ys.len() {
            let g = extrapolate(
                &rows,
                k,
                k.checked_sub(1).filter(|&p| p >= k0),
                k.checked_sub(2).filter(|&p| p >= k0),
            );
            rows[k] = self.solve(ys[k], g)?;
        }
        for k in (0..k0).rev() {
            let p = k + 1;
            let q = if k + 2 < ys.len() && k + 2 <= k0 + 1 {
                Some(k + 2)
            } else {
                None
            };
            let g = extrapolate(&rows, k, Some(p), q);
            rows[k] = self.solve(ys[k], g)?;
        }
        Ok(ConstraintTable::from_states(
            rows,
            self.z0,
            self.track.nominal_radius,
            self.opts.jump_threshold,
        ))
    }
}

/// Uniform grid from `lo` to `hi` \[m\] with `step` \[m\] (checked; at most 10⁶ points).
pub fn grid(lo: f64, hi: f64, step: f64) -> Result<Vec<f64>> {
    crate::error::finite("y_min", lo)?;
    crate::error::finite("y_max", hi)?;
    check_positive("y_step", step)?;
    if hi < lo {
        return Err(ContactError::InvalidInput {
            name: "y_max",
            value: hi,
            reason: "must be >= y_min",
        });
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize + 1;
    if n > 1_000_000 {
        return Err(ContactError::InvalidInput {
            name: "y_step",
            value: step,
            reason: "more than 10^6 table rows",
        });
    }
    Ok((0..n).map(|i| lo + step * i as f64).collect())
}

/// Constraint functions vs lateral displacement (columns of equal length).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConstraintTable {
    /// The solved states.
    pub states: Vec<ContactState>,
    /// Lateral displacement y \[m\].
    pub y: Vec<f64>,
    /// Roll φ \[rad\].
    pub roll: Vec<f64>,
    /// Vertical rise of the axle over its centred position (positive up) \[m\].
    pub rise: Vec<f64>,
    /// Rolling-radius difference Δr = r_R − r_L \[m\].
    pub delta_r: Vec<f64>,
    /// Contact-angle difference δ_R − δ_L \[rad\].
    pub delta_angle_difference: Vec<f64>,
    /// Local conicity dΔr/dy / 2 \[-\] (central differences).
    pub conicity_local: Vec<f64>,
    /// Secant conicity Δr / (2y) \[-\] (the local value at y = 0).
    pub conicity_secant: Vec<f64>,
    /// Lateral gravitational force of the rails on the wheelset per axle load F_y/W \[-\], from the
    /// statics of the rigid frictionless wheelset (≈ (tan δ_L − tan δ_R)/2; equals −d(rise)/dy).
    pub gravitational_force_per_load: Vec<f64>,
    /// Lateral gravitational stiffness per axle load −d(F_y/W)/dy \[1/m\].
    pub gravitational_stiffness_lateral: Vec<f64>,
    /// Yaw gravitational stiffness per axle load −(e_L tan δ_L + e_R tan δ_R)/2 \[m\], e the
    /// lateral arms of the contacts from the wheelset centre (negative: destabilising).
    pub gravitational_stiffness_yaw: Vec<f64>,
    /// Rows where the left wheel's contact jumps from the previous row.
    pub jump_left: Vec<bool>,
    /// Rows where the right wheel's contact jumps from the previous row.
    pub jump_right: Vec<bool>,
    /// Rolling-line offset: the displacement where Δr = 0 nearest y = 0 \[m\] (NaN if none).
    pub rolling_line_offset: f64,
}

/// Lateral force of the rails on the rigid, frictionless wheelset per axle load, from the statics of
/// the two normal forces, the axle load at the axle centre and a lateral holding force there
/// (force balance in y and z, moment about x) \[-\].
fn lateral_force_per_load(s: &ContactState) -> f64 {
    let (sl, cl) = s.left.angle.sin_cos();
    let (sr, cr) = s.right.angle.sin_cos();
    let (ply, plz) = (s.left.track_y - s.y, s.left.rail_height - s.z_axle);
    let (pry, prz) = (s.right.track_y - s.y, s.right.rail_height - s.z_axle);
    // N_L·cL + N_R·cR = 1 ;  N_L·(−ply·cL − plz·sL) + N_R·(−pry·cR + prz·sR) = 0
    let (a11, a12) = (cl, cr);
    let (a21, a22) = (-ply * cl - plz * sl, -pry * cr + prz * sr);
    let det = a11 * a22 - a12 * a21;
    let nl = a22 / det;
    let nr = -a21 / det;
    nl * sl - nr * sr
}

fn central_diff(x: &[f64], f: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            if n < 2 {
                return f64::NAN;
            }
            let (a, b) = if i == 0 {
                (0, 1)
            } else if i + 1 == n {
                (n - 2, n - 1)
            } else {
                (i - 1, i + 1)
            };
            (f[b] - f[a]) / (x[b] - x[a])
        })
        .collect()
}

impl ConstraintTable {
    /// Build the derived columns from solved states.
    pub fn from_states(states: Vec<ContactState>, z0: f64, _r0: f64, jump: f64) -> ConstraintTable {
        let y: Vec<f64> = states.iter().map(|s| s.y).collect();
        let roll = states.iter().map(|s| s.roll).collect();
        let rise = states.iter().map(|s| -(s.z_axle - z0)).collect();
        let delta_r: Vec<f64> = states
            .iter()
            .map(|s| s.right.radius - s.left.radius)
            .collect();
        let dd = states
            .iter()
            .map(|s| s.right.angle - s.left.angle)
            .collect();
        let fy: Vec<f64> = states.iter().map(lateral_force_per_load).collect();
        let kl: Vec<f64> = central_diff(&y, &fy).into_iter().map(|v| -v).collect();
        let ky = states
            .iter()
            .map(|s| {
                -0.5 * ((s.left.track_y - s.y).abs() * s.left.angle.tan()
                    + (s.right.track_y - s.y).abs() * s.right.angle.tan())
            })
            .collect();
        let cl: Vec<f64> = central_diff(&y, &delta_r)
            .into_iter()
            .map(|v| 0.5 * v)
            .collect();
        let cs = (0..y.len())
            .map(|i| {
                if y[i].abs() > 1e-12 {
                    delta_r[i] / (2.0 * y[i])
                } else {
                    cl[i]
                }
            })
            .collect();
        let mut jl = vec![false; y.len()];
        let mut jr = vec![false; y.len()];
        for i in 1..y.len() {
            jl[i] = (states[i].left.wheel_y - states[i - 1].left.wheel_y).abs() > jump;
            jr[i] = (states[i].right.wheel_y - states[i - 1].right.wheel_y).abs() > jump;
        }
        let mut rlo = f64::NAN;
        for i in 1..y.len() {
            let (a, b) = (delta_r[i - 1], delta_r[i]);
            if a == 0.0 || a * b < 0.0 {
                let yz = if a == 0.0 {
                    y[i - 1]
                } else {
                    y[i - 1] + (y[i] - y[i - 1]) * a / (a - b)
                };
                if rlo.is_nan() || yz.abs() < rlo.abs() {
                    rlo = yz;
                }
            }
        }
        if let (Some(&last), Some(&yl)) = (delta_r.last(), y.last()) {
            if last == 0.0 && (rlo.is_nan() || yl.abs() < rlo.abs()) {
                rlo = yl;
            }
        }
        ConstraintTable {
            states,
            y,
            roll,
            rise,
            delta_r,
            delta_angle_difference: dd,
            conicity_local: cl,
            conicity_secant: cs,
            gravitational_force_per_load: fy,
            gravitational_stiffness_lateral: kl,
            gravitational_stiffness_yaw: ky,
            jump_left: jl,
            jump_right: jr,
            rolling_line_offset: rlo,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// True when the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }
}
