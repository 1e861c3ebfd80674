//! A small assembler of [`Model`]s: bodies, mass couplings and elements by name.

use crate::error::{CoreError, Result};
use crate::model::{
    Body, Coordinate, CreepCoefficients, Dof, DofKind, Element, FrictionLoad, MassCoupling, Model,
};

/// A coordinate from `(dof, coefficient)` pairs.
pub(crate) fn coord(terms: &[(&str, f64)]) -> Coordinate {
    terms.iter().map(|(k, v)| ((*k).to_string(), *v)).collect()
}

/// A coordinate from owned `(dof, coefficient)` pairs.
pub(crate) fn coord_owned(terms: Vec<(String, f64)>) -> Coordinate {
    terms.into_iter().collect()
}

/// `Some(k)` for a stick stiffness k > 0, `None` (rigid slider) for 0.
fn stick(k: f64) -> Option<f64> {
    (k != 0.0).then_some(k)
}

/// Wheel/rail contact of one wheelset, as the description's `wheel_rail` element.
pub(crate) struct Contact<'a> {
    pub creep: CreepCoefficients,
    pub creep_scale: f64,
    pub conicity: f64,
    pub rolling_radius: f64,
    pub contact_half_spacing: f64,
    pub gravitational_stiffness: f64,
    pub gravitational_yaw_stiffness: f64,
    pub contact_angle_slope: f64,
    pub roll_slope: f64,
    pub geometry: Option<&'a crate::model::ConstraintFunctions>,
    /// Static axle load W \[N\] (the element's `contact.axle_load`), if known.
    pub axle_load: Option<f64>,
    /// Vermeulen–Johnson saturation of the creep forces with this coefficient of friction μ \[-\]
    /// (the element's `contact.creep_law` and `contact.friction_coefficient`; needs `axle_load`).
    pub saturation: Option<f64>,
}

impl Contact<'_> {
    /// Conical wheels: creep f11, f22 and conicity only.
    pub(crate) fn conical(
        f11: f64,
        f22: f64,
        conicity: f64,
        rolling_radius: f64,
        contact_half_spacing: f64,
    ) -> Contact<'static> {
        Contact {
            creep: CreepCoefficients {
                f11,
                f22,
                f23: 0.0,
                f33: 0.0,
            },
            creep_scale: 1.0,
            conicity,
            rolling_radius,
            contact_half_spacing,
            gravitational_stiffness: 0.0,
            gravitational_yaw_stiffness: 0.0,
            contact_angle_slope: 0.0,
            roll_slope: 0.0,
            geometry: None,
            axle_load: None,
            saturation: None,
        }
    }
}

/// A model under construction.
pub(crate) struct Builder {
    pub model: Model,
}

impl Builder {
    pub(crate) fn new(name: impl Into<String>, description: impl Into<String>) -> Builder {
        Builder {
            model: Model {
                name: name.into(),
                description: description.into(),
                bodies: Vec::new(),
                mass_coupling: Vec::new(),
                elements: Vec::new(),
            },
        }
    }

    /// A body with DOFs `(kind, inertia)` (inertia \[kg\] or \[kg·m²\]).
    pub(crate) fn body(&mut self, name: &str, dofs: &[(DofKind, f64)]) {
        self.model.bodies.push(Body {
            name: name.to_string(),
            dofs: dofs
                .iter()
                .map(|&(kind, inertia)| Dof {
                    kind,
                    inertia,
                    name: None,
                })
                .collect(),
        });
    }

    /// The symmetric mass-matrix term M\[a, b\] = M\[b, a\] = value.
    pub(crate) fn couple(&mut self, a: &str, b: &str, value: f64) {
        self.model.mass_coupling.push(MassCoupling {
            a: a.to_string(),
            b: b.to_string(),
            value,
        });
    }

    pub(crate) fn spring(&mut self, name: &str, deflection: Coordinate, stiffness: f64) {
        self.model.elements.push(Element::Spring {
            name: name.to_string(),
            deflection,
            stiffness,
        });
    }

    pub(crate) fn damper(&mut self, name: &str, deflection: Coordinate, damping: f64) {
        self.model.elements.push(Element::Damper {
            name: name.to_string(),
            deflection,
            damping,
        });
    }

    /// Coulomb friction of break-out F₀, with a stick stiffness (0: rigid) and optional load.
    pub(crate) fn friction(
        &mut self,
        name: &str,
        deflection: Coordinate,
        break_out: f64,
        stick_stiffness: f64,
        load: Option<FrictionLoad>,
    ) {
        self.model.elements.push(Element::CoulombFriction {
            name: name.to_string(),
            deflection,
            break_out,
            stick_stiffness: stick(stick_stiffness),
            load,
        });
    }

    pub(crate) fn clearance(&mut self, name: &str, deflection: Coordinate, gap: f64, k: f64) {
        self.model.elements.push(Element::Clearance {
            name: name.to_string(),
            deflection,
            gap,
            stiffness: k,
        });
    }

    pub(crate) fn centerplate(
        &mut self,
        name: &str,
        deflection: Coordinate,
        friction_coefficient: f64,
        load: f64,
        radius: f64,
        stick_stiffness: f64,
    ) {
        self.model.elements.push(Element::CenterplateFriction {
            name: name.to_string(),
            deflection,
            friction_coefficient,
            load,
            radius,
            stick_stiffness: stick(stick_stiffness),
        });
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn side_bearings(
        &mut self,
        name: &str,
        deflection: Coordinate,
        friction_coefficient: f64,
        preload: f64,
        arm: f64,
        stick_stiffness: f64,
    ) {
        self.model.elements.push(Element::SideBearings {
            name: name.to_string(),
            deflection,
            friction_coefficient,
            preload,
            arm,
            stick_stiffness: stick(stick_stiffness),
        });
    }

    pub(crate) fn wheel_rail(
        &mut self,
        name: &str,
        lateral: Coordinate,
        yaw: Coordinate,
        torsion: Option<Coordinate>,
        position: f64,
        c: &Contact<'_>,
    ) -> Result<()> {
        // Built through the description's serde form, so that fields the element gains later
        // (with their defaults) need no change here.
        let tabulated = c.geometry.is_some();
        let numbers = |v: f64| if tabulated { 0.0 } else { v };
        let mut e = serde_json::json!({
            "type": "wheel_rail",
            "name": name,
            "lateral": lateral,
            "yaw": yaw,
            "creep": c.creep,
            "creep_scale": c.creep_scale,
            "conicity": numbers(c.conicity),
            "rolling_radius": c.rolling_radius,
            "contact_half_spacing": c.contact_half_spacing,
            "gravitational_stiffness": numbers(c.gravitational_stiffness),
            "gravitational_yaw_stiffness": c.gravitational_yaw_stiffness,
            "contact_angle_slope": numbers(c.contact_angle_slope),
            "roll_slope": numbers(c.roll_slope),
            "position": position,
        });
        if let Some(t) = torsion {
            e["torsion"] = serde_json::json!(t);
        }
        if let Some(g) = c.geometry {
            e["geometry"] = serde_json::json!(g);
        }
        if let Some(w) = c.axle_load {
            e["contact"] = serde_json::json!({ "axle_load": w });
        }
        if let Some(mu) = c.saturation {
            e["contact"]["creep_law"] = serde_json::json!({ "law": "vermeulen_johnson" });
            e["contact"]["friction_coefficient"] = serde_json::json!(mu);
        }
        let element: Element = serde_json::from_value(e)
            .map_err(|e| CoreError::InvalidModel(format!("wheel/rail element {name}: {e}")))?;
        self.model.elements.push(element);
        Ok(())
    }
}
