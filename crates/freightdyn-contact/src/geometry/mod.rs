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
mod search;
mod table;

pub use elastic::{ElasticContact, ElasticOptions, ElasticState};
pub use sampled::{SampledProfile, DEFAULT_STEP, MAX_SLOPE_ANGLE, NOISE_BACKTRACK};
use search::*;
pub use table::{grid, grid_len, ConstraintTable, MAX_TABLE_ROWS};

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

/// Largest spline smoothing parameter λ \[m³\] the contact search accepts: with profile points
/// 0.5 mm apart, λ = 1e-4 m³ smooths over about (λ·h)^(1/4) ≈ 9 cm, the whole profile.
pub const MAX_SPLINE_LAMBDA: f64 = 1e-4;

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
        // Plausibility: values beyond these are a unit mistake (millimetres for metres), not a
        // track; the contact search would run and give nonsense.
        for (name, v, lo, hi, reason) in [
            (
                "gauge",
                track.gauge,
                0.3,
                2.5,
                "track gauge [m] must be in [0.3, 2.5] (standard 1.435)",
            ),
            (
                "gauge_height",
                track.gauge_height,
                0.0,
                0.05,
                "gauge-point depth [m] must be in (0, 0.05] (Europe 0.014, North America 0.015875)",
            ),
            (
                "nominal_radius",
                track.nominal_radius,
                0.05,
                2.0,
                "nominal wheel radius [m] must be in [0.05, 2] (freight 0.38 to 0.46)",
            ),
        ] {
            if !(lo..=hi).contains(&v) {
                return Err(ContactError::InvalidInput {
                    name,
                    value: v,
                    reason,
                });
            }
        }
        if let Smoothing::CubicSpline { lambda } = opts.smoothing {
            if lambda > MAX_SPLINE_LAMBDA {
                return Err(ContactError::InvalidInput {
                    name: "smoothing",
                    value: lambda,
                    reason: "spline smoothing parameter λ [m³] above 1e-4 flattens the profile (usual 0 \
                             to 1e-7 m³; CONTACT's λ is in mm³, 1e9 times the value in m³)",
                });
            }
        }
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
}
