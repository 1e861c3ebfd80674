//! The one model description of a vehicle: bodies with degrees of freedom, and connection elements.
//!
//! A [`Model`] is plain data (saved and loaded as TOML, exchanged with Python as JSON), compiled
//! by [`compile`] into the form the analyses read. Every analysis works from it: linear analysis
//! uses each element's linear gains, quasi-linear analysis their describing functions, and
//! simulation their force laws, all three defined per element in [`crate::elements`]. No analysis
//! writes a model's equations again.
//!
//! # Degrees of freedom and coordinates
//! Each body lists its DOFs (lateral, yaw, roll, warp, axle torsion, car-body bending or torsion,
//! ...), each with its generalised inertia: mass \[kg\] for a translation, moment of inertia \[kg·m²\]
//! for a rotation. A DOF is named `"<body>.<kind>"` (or `"<body>.<name>"` when given a name). The
//! mass matrix is constant (small motions about tangent track): the diagonal of DOF inertias plus
//! optional symmetric [`MassCoupling`] terms.
//!
//! Every element acts across one or more *coordinates*, each a linear combination of DOFs,
//! d = Σ cᵢ qᵢ (for a lateral spring at height h between a frame and a bolster,
//! d = y_bolster + h·φ_bolster − y_frame − h·φ_frame). By virtual work an element force f along
//! d gives generalised forces Qᵢ = −cᵢ·f (the element resists its deflection; see
//! `docs/conventions.md`).
//!
//! # Elements
//! Springs, dampers, Coulomb friction, clearances (dead band), hardening springs, the centerplate
//! friction moment, side bearings (preload and friction) act along one coordinate. The wheel/rail
//! element acts on a wheelset's lateral and yaw coordinates with Kalker's linear creep forces, the
//! rolling-radius difference (effective conicity) and gravitational stiffness.

pub mod compile;
pub mod plausible;
pub mod vehicles;

use crate::error::{CoreError, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Kind of a degree of freedom. Translations are in \[m\], rotations in \[rad\].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DofKind {
    /// Lateral displacement y \[m\], positive to the right.
    Lateral,
    /// Vertical displacement z \[m\], positive down.
    Vertical,
    /// Yaw ψ \[rad\], positive turning the front to the right.
    Yaw,
    /// Roll φ \[rad\], positive lowering the right side.
    Roll,
    /// Pitch \[rad\], positive lowering the front.
    Pitch,
    /// Truck warp (parallelogramming of the side frames relative to the bolster) \[rad\].
    Warp,
    /// Relative rotation of the two wheels of a wheelset about the axle \[rad\].
    AxleTorsion,
    /// Car-body lateral bending (two-mass approximation) \[m\].
    Bending,
    /// Car-body torsion (two-mass approximation) \[rad\].
    Torsion,
    /// Anything else; give the DOF a name.
    Other,
}

impl DofKind {
    fn as_str(self) -> &'static str {
        match self {
            DofKind::Lateral => "lateral",
            DofKind::Vertical => "vertical",
            DofKind::Yaw => "yaw",
            DofKind::Roll => "roll",
            DofKind::Pitch => "pitch",
            DofKind::Warp => "warp",
            DofKind::AxleTorsion => "axle_torsion",
            DofKind::Bending => "bending",
            DofKind::Torsion => "torsion",
            DofKind::Other => "other",
        }
    }
}

/// One degree of freedom of a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dof {
    /// What the coordinate is.
    pub kind: DofKind,
    /// Generalised inertia: mass \[kg\] for translations, moment of inertia \[kg·m²\] for rotations.
    pub inertia: f64,
    /// Optional name within the body (defaults to the kind); the DOF is `"<body>.<name>"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// A rigid (or lumped) body and its DOFs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Unique body name, e.g. `"front_truck.leading_wheelset"`-style names are allowed.
    pub name: String,
    /// The body's DOFs.
    pub dofs: Vec<Dof>,
}

/// A symmetric off-diagonal mass-matrix entry `M[a][b] = M[b][a] = value`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassCoupling {
    /// First DOF name.
    pub a: String,
    /// Second DOF name.
    pub b: String,
    /// Coupling inertia \[kg·m\] (translation–rotation) or \[kg·m²\] / \[kg\].
    pub value: f64,
}

/// A coordinate d = Σ cᵢ qᵢ: DOF name → coefficient cᵢ (the coefficient's unit makes d a length
/// \[m\] or an angle \[rad\]).
pub type Coordinate = BTreeMap<String, f64>;

/// Kalker creep coefficients of one wheel \[N\] (f23 \[N·m\], f33 \[N·m²\]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreepCoefficients {
    /// Longitudinal f11 = G·a·b·C11 \[N\].
    pub f11: f64,
    /// Lateral f22 = G·a·b·C22 \[N\].
    pub f22: f64,
    /// Lateral/spin f23 = G·(ab)^{3/2}·C23 \[N·m\].
    #[serde(default)]
    pub f23: f64,
    /// Spin f33 = G·(ab)²·C33 \[N·m²\].
    #[serde(default)]
    pub f33: f64,
}

/// One connection element of the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Element {
    /// Linear spring f = k·d.
    Spring {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Stiffness k \[N/m\] or \[N·m/rad\], ≥ 0.
        stiffness: f64,
    },
    /// Linear viscous damper f = c·ḋ.
    Damper {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Damping c \[N·s/m\] or \[N·m·s/rad\], ≥ 0.
        damping: f64,
    },
    /// Coulomb (dry) friction f = F·sign(ḋ) while slipping, |f| ≤ F while stuck; with
    /// `stick_stiffness` a spring in series with the slider (Jenkins element); with `load` a
    /// break-out that follows a normal load (a friction wedge).
    CoulombFriction {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Break-out (slip) force F₀ \[N\] or moment \[N·m\], ≥ 0 (the constant part when `load` is
        /// given).
        break_out: f64,
        /// Stiffness k_s of the compliance in series with the slider \[N/m\] or \[N·m/rad\], > 0:
        /// the element sticks as this spring until its force reaches the break-out (a wedge's
        /// contact and column compliance). Absent: a rigid slider.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        stick_stiffness: Option<f64>,
        /// Load-dependent part of the break-out, F = F₀ + μ·max(N, 0).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        load: Option<FrictionLoad>,
    },
    /// Clearance (dead band): f = 0 for |d| ≤ gap, k·(d ∓ gap) outside.
    Clearance {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Half width of the dead band \[m\] or \[rad\], ≥ 0.
        gap: f64,
        /// Stiffness outside the band \[N/m\] or \[N·m/rad\], ≥ 0.
        stiffness: f64,
    },
    /// Hardening spring f = k·d + k₃·d³.
    HardeningSpring {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Linear stiffness k \[N/m\], ≥ 0.
        stiffness: f64,
        /// Cubic coefficient k₃ \[N/m³\], ≥ 0.
        cubic: f64,
    },
    /// Centerplate friction moment: a flat bowl under load W with friction μ and radius R gives a
    /// break-out moment (2/3)·μ·W·R (uniform pressure over the disc) about the relative yaw.
    CenterplateFriction {
        /// Unique element name.
        name: String,
        /// Relative yaw coordinate (car body minus bolster) \[rad\].
        deflection: Coordinate,
        /// Friction coefficient μ \[-\] (dry ≈ 0.2–0.4, lubricated ≈ 0.05–0.1).
        friction_coefficient: f64,
        /// Vertical load on the centerplate W \[N\].
        load: f64,
        /// Centerplate bowl radius R \[m\].
        radius: f64,
        /// Torsional stiffness in series with the friction moment \[N·m/rad\], > 0 (the bowl's
        /// and bolster's compliance: it sticks as this spring below the break-out). Absent: rigid.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        stick_stiffness: Option<f64>,
    },
    /// A pair of side bearings with preload P each at ±arm from the truck centre: friction moment
    /// break-out 2·μ·P·arm about the relative yaw.
    SideBearings {
        /// Unique element name.
        name: String,
        /// Relative yaw coordinate (car body minus bolster) \[rad\].
        deflection: Coordinate,
        /// Friction coefficient μ \[-\].
        friction_coefficient: f64,
        /// Preload of each side bearing P \[N\].
        preload: f64,
        /// Lateral distance of each bearing from the truck centre \[m\].
        arm: f64,
        /// Torsional stiffness in series with the friction moment \[N·m/rad\], > 0. Absent: rigid.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        stick_stiffness: Option<f64>,
    },
    /// A wheelset's wheel/rail forces on tangent track: Kalker's linear creep forces (both
    /// wheels) with the creepages of the rolling-radius difference (conicity), the contact-angle
    /// difference (spin) and the wheelset roll constraint, plus the gravitational stiffnesses.
    /// The geometry is given either as numbers (conicity, slopes, stiffness) or as tabulated
    /// constraint functions ([`ConstraintFunctions`]) that the linearisation turns into describing
    /// functions at the element's operating amplitude.
    WheelRail {
        /// Unique element name.
        name: String,
        /// Wheelset lateral displacement coordinate y \[m\].
        lateral: Coordinate,
        /// Wheelset yaw coordinate ψ \[rad\].
        yaw: Coordinate,
        /// Optional relative rotation of the two wheels about the axle ϑ \[rad\] (axle torsion or
        /// independently rotating wheels): the right wheel turns by +ϑ/2, the left by −ϑ/2.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        torsion: Option<Coordinate>,
        /// Creep coefficients of each wheel.
        creep: CreepCoefficients,
        /// Scale on all creep coefficients (field values are 20–100 % of Kalker's) \[-\].
        #[serde(default = "one")]
        creep_scale: f64,
        /// Effective conicity λ \[-\] (0 when `geometry` is given).
        #[serde(default)]
        conicity: f64,
        /// Centred rolling radius r₀ \[m\].
        rolling_radius: f64,
        /// Half the lateral distance between the contact points l (a) \[m\].
        contact_half_spacing: f64,
        /// Lateral gravitational stiffness k_gy \[N/m\] (Q_y = −k_gy·y; > 0 restores).
        #[serde(default)]
        gravitational_stiffness: f64,
        /// Gravitational yaw stiffness k_gψ \[N·m/rad\] (Q_ψ = −k_gψ·ψ; usually < 0).
        #[serde(default)]
        gravitational_yaw_stiffness: f64,
        /// Slope of the contact-angle difference d(δ_R − δ_L)/dy \[rad/m\] (spin creepage from the
        /// contact angles; 0 for a cone on knife-edge rails).
        #[serde(default, skip_serializing_if = "is_zero")]
        contact_angle_slope: f64,
        /// Slope of the wheelset roll constraint dφ_w/dy \[rad/m\] (φ_w positive right side down, so
        /// usually < 0: ≈ −λ/l).
        #[serde(default, skip_serializing_if = "is_zero")]
        roll_slope: f64,
        /// Tabulated constraint functions; when given, the linearisation replaces `conicity`,
        /// `gravitational_stiffness`, `contact_angle_slope` and `roll_slope` (which must then be 0)
        /// by their describing functions at the element's operating amplitude.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        geometry: Option<Box<ConstraintFunctions>>,
        /// Data of the nonlinear force law (creep law, friction, loads, material, flange); absent:
        /// Kalker's linear creep with the coefficients `creep`, no flange (the linear element).
        /// The linearisation reads only the flange from it (a dead band's describing function)
        /// and, with `creep_at_ellipse`, the centred creep coefficients.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        contact: Option<Box<WheelRailContact>>,
        /// Longitudinal position of the wheelset's axle in the vehicle, positive forward (towards
        /// the direction of travel) \[m\]. A track input reaches this wheelset after the delay
        /// (x_max − x)/V, x_max being the leading wheelset's position. Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        position: f64,
    },
}

/// The creep-force law of a nonlinear wheel/rail element (forces on the wheel, opposing the
/// creepage; `docs/conventions.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum CreepLaw {
    /// Kalker's linear theory: F_x = −f11 ξ, F_y = −f22 η − f23 φ, M_z = f23 η − f33 φ.
    #[default]
    Linear,
    /// Vermeulen–Johnson saturation of the linear (ξ, η) forces without spin (the Cooperrider
    /// bogie's form): u = √((f11 ξ)² + (f22 η)²)/(μN), F = μN(u − u²/3 + u³/27) for u < 3, μN
    /// beyond, along the linear force's direction; needs f23 = f33 = 0.
    VermeulenJohnson,
    /// Shen–Hedrick–Elkins: the same cubic applied to the linear forces including spin
    /// ([`freightdyn_contact::creep::shen_hedrick_elkins`]).
    ShenHedrickElkins,
    /// Polach's method ([`freightdyn_contact::creep::polach`]) with reduction factors k_A, k_S
    /// \[-\]; needs the contact ellipse (geometry curvatures or `ellipse`).
    Polach {
        /// Reduction factor in the area of adhesion k_A \[-\].
        #[serde(default = "one")]
        k_a: f64,
        /// Reduction factor in the area of slip k_S \[-\].
        #[serde(default = "one")]
        k_s: f64,
    },
    /// A creep table ([`freightdyn_contact::creep::table::CreepTable`]) made by FASTSIM or the
    /// exact theory; needs the contact ellipse. Unset grid fields take
    /// `TableSpec::fastsim_default`'s values.
    Table {
        /// `"fastsim"` or `"exact"`.
        theory: CreepTableTheory,
        /// Ellipse ratios a/b of the table \[-\], increasing.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ellipse_ratios: Option<Vec<f64>>,
        /// Points per creepage axis (odd, 3–101).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        points: Option<usize>,
        /// Range of the normalised creepages χ, ψ, ϕ \[-\].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        range: Option<[f64; 3]>,
        /// Elements per direction of each theory solve.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        grid: Option<usize>,
    },
    /// FASTSIM ([`freightdyn_contact::creep::fastsim::fastsim_totals`], strips, elliptic
    /// bound, three flexibilities) solved at every evaluation on each wheel's own ellipse;
    /// allocation-free. Needs the contact ellipse.
    Fastsim {
        /// Elements per strip and number of strips (1–4096; default 10).
        #[serde(default = "ten")]
        grid: usize,
    },
    /// Kalker's exact theory ([`freightdyn_contact::creep::exact::exact`], Hertzian pressure
    /// at the element centres) solved at every evaluation: about 0.2 ms per wheel on 11 × 11,
    /// and it allocates its work arrays per call. Needs the contact ellipse.
    Exact {
        /// Elements per direction (5–512; default 11).
        #[serde(default = "eleven")]
        grid: usize,
    },
}

fn ten() -> usize {
    10
}

fn eleven() -> usize {
    11
}

/// The theory that fills a creep table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CreepTableTheory {
    /// Kalker's simplified theory FASTSIM.
    Fastsim,
    /// Kalker's exact theory.
    Exact,
}

/// Elastic constants of wheel and rail (the same for both) \[Pa\], \[-\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactMaterial {
    /// Young's modulus E \[Pa\] (steel 210 GPa).
    pub young_modulus: f64,
    /// Poisson's ratio ν \[-\] (steel 0.28).
    pub poisson_ratio: f64,
}

impl Default for ContactMaterial {
    fn default() -> Self {
        ContactMaterial {
            young_modulus: 2.1e11,
            poisson_ratio: 0.28,
        }
    }
}

/// Contact-ellipse semi-axes at the static wheel load \[m\] (a along the rolling direction); at
/// another normal force N they scale as (N/N₀)^{1/3} (Hertz, fixed curvatures).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipseSemiAxes {
    /// Semi-axis along the rolling direction a \[m\].
    pub a: f64,
    /// Semi-axis across it b \[m\].
    pub b: f64,
}

/// A flange contact as a dead-band lateral spring on the wheelset (the Cooperrider bogie's form):
/// F = −k₀·(y − δ·sign y) for |y| > δ, else 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlangeSpring {
    /// Flange clearance δ \[m\], ≥ 0.
    pub clearance: f64,
    /// Lateral stiffness k₀ beyond the clearance \[N/m\], ≥ 0.
    pub stiffness: f64,
}

/// Data of the nonlinear wheel/rail force law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WheelRailContact {
    /// Creep-force law (default linear).
    #[serde(default, skip_serializing_if = "is_linear_law")]
    pub creep_law: CreepLaw,
    /// Coefficient of friction μ \[-\], > 0 for the saturating laws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<f64>,
    /// Static axle load W \[N\] (each wheel carries W/2): the normal forces, the saturation and the
    /// Hertz ellipses follow from it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axle_load: Option<f64>,
    /// Elastic constants of wheel and rail (default steel: 210 GPa, 0.28).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<ContactMaterial>,
    /// Contact-ellipse semi-axes at the static wheel load, used when the geometry gives no
    /// curvatures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ellipse: Option<EllipseSemiAxes>,
    /// Creep coefficients from Kalker's theory at each wheel's own ellipse (times `creep_scale`)
    /// instead of the element's `creep`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub creep_at_ellipse: bool,
    /// Flange contact as a dead-band lateral spring.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flange: Option<FlangeSpring>,
}

fn is_linear_law(l: &CreepLaw) -> bool {
    *l == CreepLaw::Linear
}

/// The normal load of a friction surface as a model quantity: N = N₀ + k_N·d_N \[N\], where d_N is
/// a coordinate of the model (a wedge's load follows the deflection of its bolster spring nest).
/// The break-out becomes F = F₀ + μ·max(N, 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionLoad {
    /// Friction coefficient μ \[-\] (dry steel on steel 0.2–0.5).
    pub friction_coefficient: f64,
    /// Normal load in the centred position N₀ \[N\], ≥ 0.
    pub static_load: f64,
    /// Coordinate d_N whose deflection changes the load \[m\] (absent: a constant load).
    #[serde(default, skip_serializing_if = "Coordinate::is_empty")]
    pub coordinate: Coordinate,
    /// Load per unit deflection of that coordinate k_N \[N/m\] (a spring-nest stiffness times the
    /// wedge's load share).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub stiffness: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Wheel/rail constraint functions of one wheelset vs its lateral displacement y (rigid contact
/// geometry, e.g. `freightdyn_contact::geometry::ConstraintTable`; signs of `docs/conventions.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintFunctions {
    /// Lateral displacement y \[m\], strictly increasing; the table must span ± the amplitude.
    pub y: Vec<f64>,
    /// Rolling-radius difference Δr = r_R − r_L \[m\].
    pub delta_r: Vec<f64>,
    /// Contact-angle difference δ_R − δ_L \[rad\].
    pub contact_angle_difference: Vec<f64>,
    /// Wheelset roll φ_w \[rad\] (positive right side down).
    pub roll: Vec<f64>,
    /// Lateral force of the rails on the wheelset from the normal loads Q_y(y) \[N\] (the axle load
    /// times the table's force per load); the gravitational stiffness is its negative slope.
    pub lateral_force: Vec<f64>,
    /// Per-wheel columns of the right wheel (with `left`; both or neither): the nonlinear
    /// element's contact of each wheel. Absent: both wheels from the difference columns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub right: Option<WheelColumns>,
    /// Per-wheel columns of the left wheel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub left: Option<WheelColumns>,
}

/// One wheel's contact vs the wheelset's lateral displacement (rows of [`ConstraintFunctions::y`];
/// `freightdyn_contact::geometry::SideContact` and `ContactState`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelColumns {
    /// Rolling radius r \[m\].
    pub rolling_radius: Vec<f64>,
    /// Contact angle δ \[rad\], positive when the normal force on the wheel points to the track
    /// centre.
    pub contact_angle: Vec<f64>,
    /// Lateral position of the contact relative to the wheelset centre, track frame \[m\]
    /// (`track_y − y`; > 0 on the right wheel).
    pub contact_lateral: Vec<f64>,
    /// Depth of the contact below the axle centre, track frame \[m\] (`rail_height − z_axle`).
    pub contact_vertical: Vec<f64>,
    /// Wheel-profile lateral curvature at the contact \[1/m\], Hertz sign (convex > 0); empty when
    /// not given.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheel_curvature: Vec<f64>,
    /// Rail-profile lateral curvature at the contact \[1/m\], Hertz sign; empty when not given.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rail_curvature: Vec<f64>,
    /// Rows with two contacts on this wheel (tread and flange); empty when not given.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub two_point: Vec<bool>,
}

impl WheelColumns {
    fn validate(&self, ctx: &str, n: usize) -> Result<()> {
        for (what, col, optional) in [
            ("rolling_radius", &self.rolling_radius, false),
            ("contact_angle", &self.contact_angle, false),
            ("contact_lateral", &self.contact_lateral, false),
            ("contact_vertical", &self.contact_vertical, false),
            ("wheel_curvature", &self.wheel_curvature, true),
            ("rail_curvature", &self.rail_curvature, true),
        ] {
            if optional && col.is_empty() {
                continue;
            }
            if col.len() != n {
                return Err(invalid(format!(
                    "{ctx}: column {what} has {} rows, y has {n}",
                    col.len()
                )));
            }
            for (i, v) in col.iter().enumerate() {
                check(&format!("{ctx}: {what}[{i}]"), *v, false)?;
            }
        }
        if self.wheel_curvature.is_empty() != self.rail_curvature.is_empty() {
            return Err(invalid(format!(
                "{ctx}: give wheel_curvature and rail_curvature together"
            )));
        }
        if !self.two_point.is_empty() && self.two_point.len() != n {
            return Err(invalid(format!(
                "{ctx}: column two_point has {} rows, y has {n}",
                self.two_point.len()
            )));
        }
        for (i, r) in self.rolling_radius.iter().enumerate() {
            if *r <= 0.0 {
                return Err(invalid(format!(
                    "{ctx}: rolling_radius[{i}] = {r} m must be > 0"
                )));
            }
        }
        for (i, d) in self.contact_angle.iter().enumerate() {
            if d.abs() >= 0.5 * std::f64::consts::PI {
                return Err(invalid(format!(
                    "{ctx}: contact_angle[{i}] = {d} rad must lie in (-pi/2, pi/2)"
                )));
            }
        }
        Ok(())
    }

    /// True when the curvature columns are given.
    pub fn has_curvatures(&self) -> bool {
        !self.wheel_curvature.is_empty()
    }
}

impl ConstraintFunctions {
    /// From a contact-geometry table at axle load `axle_load` \[N\] (the lateral force is the
    /// table's force per load times it), with the per-wheel columns when `per_wheel`.
    pub fn from_table(
        table: &freightdyn_contact::geometry::ConstraintTable,
        axle_load: f64,
        per_wheel: bool,
    ) -> ConstraintFunctions {
        let wheel = |right: bool| {
            let side = |s: &freightdyn_contact::geometry::ContactState| {
                if right {
                    s.right
                } else {
                    s.left
                }
            };
            let col = |f: &dyn Fn(&freightdyn_contact::geometry::ContactState) -> f64| {
                table.states.iter().map(f).collect::<Vec<f64>>()
            };
            WheelColumns {
                rolling_radius: col(&|s| side(s).radius),
                contact_angle: col(&|s| side(s).angle),
                contact_lateral: col(&|s| side(s).track_y - s.y),
                contact_vertical: col(&|s| side(s).rail_height - s.z_axle),
                wheel_curvature: col(&|s| side(s).wheel_curvature_lateral),
                rail_curvature: col(&|s| side(s).rail_curvature_lateral),
                two_point: table
                    .states
                    .iter()
                    .map(|s| side(s).n_contacts > 1)
                    .collect(),
            }
        };
        ConstraintFunctions {
            y: table.y.clone(),
            delta_r: table.delta_r.clone(),
            contact_angle_difference: table.delta_angle_difference.clone(),
            roll: table.roll.clone(),
            lateral_force: table
                .gravitational_force_per_load
                .iter()
                .map(|f| f * axle_load)
                .collect(),
            right: per_wheel.then(|| wheel(true)),
            left: per_wheel.then(|| wheel(false)),
        }
    }

    /// Check the table (lengths, finite values, increasing y, both wheels' columns or neither);
    /// `ctx` names it in errors.
    ///
    /// # Errors
    /// `InvalidModel` naming the offending column and row.
    pub fn validate_table(&self, ctx: &str) -> Result<()> {
        self.validate(ctx)
    }

    pub(crate) fn validate(&self, ctx: &str) -> Result<()> {
        let n = self.y.len();
        if n < 2 {
            return Err(invalid(format!("{ctx}: geometry needs at least 2 rows")));
        }
        for (what, col) in [
            ("delta_r", &self.delta_r),
            ("contact_angle_difference", &self.contact_angle_difference),
            ("roll", &self.roll),
            ("lateral_force", &self.lateral_force),
        ] {
            if col.len() != n {
                return Err(invalid(format!(
                    "{ctx}: geometry column {what} has {} rows, y has {n}",
                    col.len()
                )));
            }
        }
        for i in 0..n {
            for (what, v) in [
                ("y", self.y[i]),
                ("delta_r", self.delta_r[i]),
                ("contact_angle_difference", self.contact_angle_difference[i]),
                ("roll", self.roll[i]),
                ("lateral_force", self.lateral_force[i]),
            ] {
                check(&format!("{ctx}: geometry {what}[{i}]"), v, false)?;
            }
            if i > 0 && self.y[i] <= self.y[i - 1] {
                return Err(invalid(format!(
                    "{ctx}: geometry y must increase strictly (row {i})"
                )));
            }
        }
        match (&self.right, &self.left) {
            (None, None) => {}
            (Some(r), Some(l)) => {
                r.validate(&format!("{ctx}: geometry.right"), n)?;
                l.validate(&format!("{ctx}: geometry.left"), n)?;
                if r.has_curvatures() != l.has_curvatures() {
                    return Err(invalid(format!(
                        "{ctx}: give the curvature columns for both wheels or neither"
                    )));
                }
            }
            _ => {
                return Err(invalid(format!(
                    "{ctx}: geometry needs per-wheel columns for both wheels or neither"
                )))
            }
        }
        Ok(())
    }
}

fn one() -> f64 {
    1.0
}

impl Element {
    /// The element's name.
    pub fn name(&self) -> &str {
        match self {
            Element::Spring { name, .. }
            | Element::Damper { name, .. }
            | Element::CoulombFriction { name, .. }
            | Element::Clearance { name, .. }
            | Element::HardeningSpring { name, .. }
            | Element::CenterplateFriction { name, .. }
            | Element::SideBearings { name, .. }
            | Element::WheelRail { name, .. } => name,
        }
    }
}

/// A complete vehicle (or subsystem) model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Model name.
    pub name: String,
    /// Free text: what it is, where its parameters come from.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Bodies with their DOFs.
    pub bodies: Vec<Body>,
    /// Off-diagonal mass-matrix terms.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mass_coupling: Vec<MassCoupling>,
    /// Connection elements.
    #[serde(default)]
    pub elements: Vec<Element>,
}

fn invalid(msg: impl Into<String>) -> CoreError {
    CoreError::InvalidModel(msg.into())
}

fn check(what: &str, value: f64, nonneg: bool) -> Result<f64> {
    if !value.is_finite() {
        return Err(invalid(format!("{what} = {value}: must be finite")));
    }
    if nonneg && value < 0.0 {
        return Err(invalid(format!("{what} = {value}: must be >= 0")));
    }
    Ok(value)
}

impl Model {
    /// Read a model from TOML text.
    pub fn from_toml(text: &str) -> Result<Model> {
        toml::from_str(text).map_err(|e| invalid(format!("cannot read model TOML: {e}")))
    }

    /// Write the model as TOML text.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| invalid(format!("cannot write model TOML: {e}")))
    }

    /// Read a model from JSON text (the Python exchange format).
    pub fn from_json(text: &str) -> Result<Model> {
        serde_json::from_str(text).map_err(|e| invalid(format!("cannot read model JSON: {e}")))
    }

    /// A copy of the model with one parameter changed, named by a dotted path: an element's
    /// field `"<element>.<field>"` (nested fields with more dots, e.g. `"contact.creep.f11"` or
    /// `"wedge.load.friction_coefficient"`), or a DOF's inertia `"<body>.<dof>.inertia"` (the DOF
    /// named by its name or kind). The value is in the field's own SI unit. The copy is not
    /// validated here; compile it.
    pub fn with_parameter(&self, path: &str, value: f64) -> Result<Model> {
        let bad = |why: String| invalid(format!("parameter {path:?}: {why}"));
        if !value.is_finite() {
            return Err(bad(format!("value {value} must be finite")));
        }
        let mut doc = serde_json::to_value(self).map_err(|e| bad(e.to_string()))?;
        // Element and body names may contain dots: the longest name that prefixes the path wins.
        let prefixed = |name: &str| {
            path.strip_prefix(name)
                .and_then(|r| r.strip_prefix('.'))
                .map(|r| (name.len(), r.to_string()))
        };
        let element = self
            .elements
            .iter()
            .enumerate()
            .filter_map(|(i, e)| prefixed(e.name()).map(|(len, rest)| (len, i, rest)))
            .max_by_key(|(len, _, _)| *len);
        let body = self
            .bodies
            .iter()
            .enumerate()
            .filter_map(|(i, b)| prefixed(&b.name).map(|(len, rest)| (len, i, rest)))
            .max_by_key(|(len, _, _)| *len);
        let rest_owned: String;
        let element_wins = match (&element, &body) {
            (Some((le, _, _)), Some((lb, _, _))) => le >= lb,
            (e, _) => e.is_some(),
        };
        let (target, rest): (&mut serde_json::Value, Vec<&str>) = match (element, body) {
            (Some((_, i, rest)), _) if element_wins => {
                rest_owned = rest;
                (&mut doc["elements"][i], rest_owned.split('.').collect())
            }
            (_, Some((_, i, rest))) => {
                rest_owned = rest;
                let parts: Vec<&str> = rest_owned.split('.').collect();
                if parts.len() != 2 || parts[1] != "inertia" {
                    return Err(bad("a body parameter is \"<body>.<dof>.inertia\"".into()));
                }
                let body_name = &self.bodies[i].name;
                let dof = doc["bodies"][i]["dofs"]
                    .as_array_mut()
                    .and_then(|ds| {
                        ds.iter_mut().find(|d| {
                            d["name"] == parts[0] || (d["name"].is_null() && d["kind"] == parts[0])
                        })
                    })
                    .ok_or_else(|| bad(format!("body {body_name:?} has no DOF {:?}", parts[0])))?;
                (dof, vec!["inertia"])
            }
            _ => {
                return Err(bad("no element or body name starts it".into()));
            }
        };
        if rest.is_empty() {
            return Err(bad("name a field of the element".into()));
        }
        let mut node = target;
        for (i, key) in rest.iter().enumerate() {
            let last = i + 1 == rest.len();
            let obj = node
                .as_object_mut()
                .ok_or_else(|| bad(format!("{key:?} is not inside a table")))?;
            if last {
                match obj.get(*key) {
                    Some(v) if v.is_number() || v.is_null() => {}
                    Some(_) => return Err(bad(format!("field {key:?} is not a number"))),
                    None => {}
                }
                obj.insert(key.to_string(), serde_json::json!(value));
                break;
            }
            node = obj
                .get_mut(*key)
                .ok_or_else(|| bad(format!("no field {key:?}")))?;
        }
        serde_json::from_value(doc).map_err(|e| bad(format!("cannot set it: {e}")))
    }

    /// Write the model as JSON text.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| invalid(format!("cannot write model JSON: {e}")))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A restrained wheelset: lateral spring `ky`, then the wheel/rail element `contact`.
    pub(crate) const WHEELSET: &str = r#"
name = "restrained wheelset"

[[bodies]]
name = "ws"
dofs = [{ kind = "lateral", inertia = 1250.0 }, { kind = "yaw", inertia = 700.0 }]

[[elements]]
type = "spring"
name = "ky"
deflection = { "ws.lateral" = 1.0 }
stiffness = 1.0e6

[[elements]]
type = "wheel_rail"
name = "contact"
lateral = { "ws.lateral" = 1.0 }
yaw = { "ws.yaw" = 1.0 }
creep = { f11 = 1.0e7, f22 = 1.0e7 }
conicity = 0.05
rolling_radius = 0.457
contact_half_spacing = 0.75
"#;

    #[test]
    fn toml_round_trip_and_compile() {
        let m = Model::from_toml(WHEELSET).unwrap();
        let again = Model::from_toml(&m.to_toml().unwrap()).unwrap();
        assert_eq!(m, again);
        let j = Model::from_json(&m.to_json().unwrap()).unwrap();
        assert_eq!(m, j);
        let c = m.compile().unwrap();
        assert_eq!(c.dof_names, vec!["ws.lateral", "ws.yaw"]);
        assert_eq!(c.mass, vec![1250.0, 0.0, 0.0, 700.0]);
        assert_eq!(c.elements.len(), 2);
    }

    #[test]
    fn rejects_inconsistent_models() {
        let m = Model::from_toml(WHEELSET).unwrap();
        let mut bad = m.clone();
        bad.bodies[0].dofs[1].inertia = 0.0;
        assert!(matches!(bad.compile(), Err(CoreError::InvalidModel(_))));
        let mut bad = m.clone();
        if let Element::Spring { deflection, .. } = &mut bad.elements[0] {
            deflection.insert("nobody.lateral".into(), 1.0);
        }
        let msg = bad.compile().unwrap_err().to_string();
        assert!(msg.contains("nobody.lateral"), "{msg}");
        let mut bad = m.clone();
        if let Element::Spring { stiffness, .. } = &mut bad.elements[0] {
            *stiffness = f64::NAN;
        }
        assert!(bad.compile().is_err());
        let mut bad = m.clone();
        bad.elements.push(bad.elements[0].clone());
        assert!(bad
            .compile()
            .unwrap_err()
            .to_string()
            .contains("used twice"));
        assert!(Model::from_toml("name = 1").is_err());
        assert!(
            Model::from_toml(&WHEELSET.replace("stiffness = 1.0e6", "stifness = 1.0e6")).is_err()
        );
    }

    #[test]
    #[allow(clippy::float_cmp)] // values set or computed exactly
    fn parameters_change_by_name() {
        let m = Model::from_toml(WHEELSET).unwrap();
        let k = m.with_parameter("ky.stiffness", 2.5e6).unwrap();
        assert!(matches!(&k.elements[0], Element::Spring { stiffness, .. } if *stiffness == 2.5e6));
        let c = m.with_parameter("contact.creep.f22", 3.0e6).unwrap();
        assert!(matches!(&c.elements[1], Element::WheelRail { creep, .. } if creep.f22 == 3.0e6));
        let i = m.with_parameter("ws.yaw.inertia", 650.0).unwrap();
        assert_eq!(i.bodies[0].dofs[1].inertia, 650.0);
        for (path, value) in [
            ("nothing.stiffness", 1.0),
            ("ky.stiffnes", 1.0),
            ("ky.name", 1.0),
            ("ky", 1.0),
            ("ws.lateral.mass", 1.0),
            ("ky.stiffness", f64::NAN),
        ] {
            let err = m.with_parameter(path, value).unwrap_err().to_string();
            assert!(err.contains(path), "{path}: {err}");
        }
    }
}
