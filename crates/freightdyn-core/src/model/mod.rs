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
//! ...), each with its generalised inertia: mass [kg] for a translation, moment of inertia [kg·m²]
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

use crate::error::{CoreError, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Kind of a degree of freedom. Translations are in [m], rotations in [rad].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DofKind {
    /// Lateral displacement y [m], positive to the right.
    Lateral,
    /// Vertical displacement z [m], positive down.
    Vertical,
    /// Yaw ψ [rad], positive turning the front to the right.
    Yaw,
    /// Roll φ [rad], positive lowering the right side.
    Roll,
    /// Pitch [rad], positive lowering the front.
    Pitch,
    /// Truck warp (parallelogramming of the side frames relative to the bolster) [rad].
    Warp,
    /// Relative rotation of the two wheels of a wheelset about the axle [rad].
    AxleTorsion,
    /// Car-body lateral bending (two-mass approximation) [m].
    Bending,
    /// Car-body torsion (two-mass approximation) [rad].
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
    /// Generalised inertia: mass [kg] for translations, moment of inertia [kg·m²] for rotations.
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

/// A symmetric off-diagonal mass-matrix entry M[a][b] = M[b][a] = value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassCoupling {
    /// First DOF name.
    pub a: String,
    /// Second DOF name.
    pub b: String,
    /// Coupling inertia [kg·m] (translation–rotation) or [kg·m²] / [kg].
    pub value: f64,
}

/// A coordinate d = Σ cᵢ qᵢ: DOF name → coefficient cᵢ (the coefficient's unit makes d a length
/// [m] or an angle [rad]).
pub type Coordinate = BTreeMap<String, f64>;

/// Kalker creep coefficients of one wheel [N] (f23 [N·m], f33 [N·m²]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreepCoefficients {
    /// Longitudinal f11 = G·a·b·C11 [N].
    pub f11: f64,
    /// Lateral f22 = G·a·b·C22 [N].
    pub f22: f64,
    /// Lateral/spin f23 = G·(ab)^{3/2}·C23 [N·m].
    #[serde(default)]
    pub f23: f64,
    /// Spin f33 = G·(ab)²·C33 [N·m²].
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
        /// Stiffness k [N/m] or [N·m/rad], ≥ 0.
        stiffness: f64,
    },
    /// Linear viscous damper f = c·ḋ.
    Damper {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Damping c [N·s/m] or [N·m·s/rad], ≥ 0.
        damping: f64,
    },
    /// Coulomb (dry) friction f = F·sign(ḋ) while slipping, |f| ≤ F while stuck.
    CoulombFriction {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Break-out (slip) force F [N] or moment [N·m], ≥ 0.
        break_out: f64,
    },
    /// Clearance (dead band): f = 0 for |d| ≤ gap, k·(d ∓ gap) outside.
    Clearance {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Half width of the dead band [m] or [rad], ≥ 0.
        gap: f64,
        /// Stiffness outside the band [N/m] or [N·m/rad], ≥ 0.
        stiffness: f64,
    },
    /// Hardening spring f = k·d + k₃·d³.
    HardeningSpring {
        /// Unique element name.
        name: String,
        /// Deflection coordinate.
        deflection: Coordinate,
        /// Linear stiffness k [N/m], ≥ 0.
        stiffness: f64,
        /// Cubic coefficient k₃ [N/m³], ≥ 0.
        cubic: f64,
    },
    /// Centerplate friction moment: a flat bowl under load W with friction μ and radius R gives a
    /// break-out moment (2/3)·μ·W·R (uniform pressure over the disc) about the relative yaw.
    CenterplateFriction {
        /// Unique element name.
        name: String,
        /// Relative yaw coordinate (car body minus bolster) [rad].
        deflection: Coordinate,
        /// Friction coefficient μ [-] (dry ≈ 0.2–0.4, lubricated ≈ 0.05–0.1).
        friction_coefficient: f64,
        /// Vertical load on the centerplate W [N].
        load: f64,
        /// Centerplate bowl radius R [m].
        radius: f64,
    },
    /// A pair of side bearings with preload P each at ±arm from the truck centre: friction moment
    /// break-out 2·μ·P·arm about the relative yaw.
    SideBearings {
        /// Unique element name.
        name: String,
        /// Relative yaw coordinate (car body minus bolster) [rad].
        deflection: Coordinate,
        /// Friction coefficient μ [-].
        friction_coefficient: f64,
        /// Preload of each side bearing P [N].
        preload: f64,
        /// Lateral distance of each bearing from the truck centre [m].
        arm: f64,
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
        /// Wheelset lateral displacement coordinate y [m].
        lateral: Coordinate,
        /// Wheelset yaw coordinate ψ [rad].
        yaw: Coordinate,
        /// Optional relative rotation of the two wheels about the axle ϑ [rad] (axle torsion or
        /// independently rotating wheels): the right wheel turns by +ϑ/2, the left by −ϑ/2.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        torsion: Option<Coordinate>,
        /// Creep coefficients of each wheel.
        creep: CreepCoefficients,
        /// Scale on all creep coefficients (field values are 20–100 % of Kalker's) [-].
        #[serde(default = "one")]
        creep_scale: f64,
        /// Effective conicity λ [-] (0 when `geometry` is given).
        #[serde(default)]
        conicity: f64,
        /// Centred rolling radius r₀ [m].
        rolling_radius: f64,
        /// Half the lateral distance between the contact points l (a) [m].
        contact_half_spacing: f64,
        /// Lateral gravitational stiffness k_gy [N/m] (Q_y = −k_gy·y; > 0 restores).
        #[serde(default)]
        gravitational_stiffness: f64,
        /// Gravitational yaw stiffness k_gψ [N·m/rad] (Q_ψ = −k_gψ·ψ; usually < 0).
        #[serde(default)]
        gravitational_yaw_stiffness: f64,
        /// Slope of the contact-angle difference d(δ_R − δ_L)/dy [rad/m] (spin creepage from the
        /// contact angles; 0 for a cone on knife-edge rails).
        #[serde(default, skip_serializing_if = "is_zero")]
        contact_angle_slope: f64,
        /// Slope of the wheelset roll constraint dφ_w/dy [rad/m] (φ_w positive right side down, so
        /// usually < 0: ≈ −λ/l).
        #[serde(default, skip_serializing_if = "is_zero")]
        roll_slope: f64,
        /// Tabulated constraint functions; when given, the linearisation replaces `conicity`,
        /// `gravitational_stiffness`, `contact_angle_slope` and `roll_slope` (which must then be 0)
        /// by their describing functions at the element's operating amplitude.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        geometry: Option<Box<ConstraintFunctions>>,
    },
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Wheel/rail constraint functions of one wheelset vs its lateral displacement y (rigid contact
/// geometry, e.g. `freightdyn_contact::geometry::ConstraintTable`; signs of `docs/conventions.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintFunctions {
    /// Lateral displacement y [m], strictly increasing; the table must span ± the amplitude.
    pub y: Vec<f64>,
    /// Rolling-radius difference Δr = r_R − r_L [m].
    pub delta_r: Vec<f64>,
    /// Contact-angle difference δ_R − δ_L [rad].
    pub contact_angle_difference: Vec<f64>,
    /// Wheelset roll φ_w [rad] (positive right side down).
    pub roll: Vec<f64>,
    /// Lateral force of the rails on the wheelset from the normal loads Q_y(y) [N] (the axle load
    /// times the table's force per load); the gravitational stiffness is its negative slope.
    pub lateral_force: Vec<f64>,
}

impl ConstraintFunctions {
    fn validate(&self, ctx: &str) -> Result<()> {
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
}
