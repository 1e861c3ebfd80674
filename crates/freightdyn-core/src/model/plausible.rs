//! Plausibility of a model description: values that pass the structural checks of
//! [`Model::compile`] but lie far outside anything a railway vehicle has — typically a quantity
//! given in the wrong unit (a rolling radius of 457.2 "m" that was meant in millimetres).
//!
//! [`check_plausible`] refuses values that are impossible for a rail vehicle (an error naming
//! the quantity, its unit and its usual range) and warns about unusual ones. The usual ranges
//! are those of freight and passenger rolling stock on standard-gauge track: wheel radii of
//! 0.3–0.55 m (a 33 in freight wheel is 0.419 m; Law & Cooperrider 1981 use 0.419 m), half
//! contact-point spacing about 0.75 m, linear creep coefficients f11, f22 of a few MN to some
//! tens of MN, body masses from about 10 kg (an axle box) to about 130 t (a loaded car body; the
//! generalised masses of car-body bending modes reach about 1000 t). The limits of what is
//! possible are wide on purpose: the validation models approach rigid limits with stiffnesses of
//! 1e13 N/m and creep coefficients of 1e10 N.

use super::{DofKind, Element, Model};
use crate::error::{CoreError, Result};

/// One plausibility range of a quantity: values outside `usual` warn, outside `possible` are
/// refused.
struct Range {
    quantity: &'static str,
    unit: &'static str,
    usual: (f64, f64),
    possible: (f64, f64),
}

const ROLLING_RADIUS: Range = Range {
    quantity: "rolling_radius",
    unit: "m",
    usual: (0.25, 0.6),
    possible: (0.05, 2.0),
};
const CONTACT_HALF_SPACING: Range = Range {
    quantity: "contact_half_spacing",
    unit: "m",
    usual: (0.5, 1.0),
    possible: (0.1, 5.0),
};
const CONICITY: Range = Range {
    quantity: "conicity",
    unit: "-",
    usual: (0.0, 0.6),
    possible: (0.0, 2.0),
};
const CREEP_COEFFICIENT: Range = Range {
    quantity: "creep coefficient f11/f22",
    unit: "N",
    usual: (1e5, 1e8),
    possible: (0.0, 1e12),
};
const CREEP_SCALE: Range = Range {
    quantity: "creep_scale",
    unit: "-",
    usual: (0.1, 1.5),
    possible: (0.0, 10.0),
};
const MASS: Range = Range {
    quantity: "mass (translational inertia)",
    unit: "kg",
    usual: (1.0, 2e6),
    possible: (1e-3, 1e8),
};
const MOMENT_OF_INERTIA: Range = Range {
    quantity: "moment of inertia",
    unit: "kg·m²",
    usual: (0.1, 1e7),
    possible: (1e-4, 1e10),
};
const STIFFNESS: Range = Range {
    quantity: "stiffness",
    unit: "N/m or N·m/rad",
    usual: (0.0, 1e10),
    possible: (0.0, 1e16),
};
const DAMPING: Range = Range {
    quantity: "damping",
    unit: "N·s/m or N·m·s/rad",
    usual: (0.0, 1e8),
    possible: (0.0, 1e13),
};
const FRICTION_COEFFICIENT: Range = Range {
    quantity: "friction_coefficient",
    unit: "-",
    usual: (0.0, 1.0),
    possible: (0.0, 5.0),
};
const COORDINATE_COEFFICIENT: Range = Range {
    quantity: "coordinate coefficient",
    unit: "m/m, m/rad or rad/m",
    usual: (0.0, 20.0),
    possible: (0.0, 1e4),
};
const LENGTH: Range = Range {
    quantity: "length",
    unit: "m",
    usual: (0.0, 3.0),
    possible: (0.0, 50.0),
};

impl Range {
    fn check(&self, owner: &str, value: f64, errors: &mut Vec<String>, warnings: &mut Vec<String>) {
        let (q, u) = (self.quantity, self.unit);
        let (lo, hi) = self.usual;
        let text = format!("{owner}: {q} = {value} {u}");
        if !value.is_finite() || value < self.possible.0 || value > self.possible.1 {
            errors.push(format!(
                "{text} is impossible for a rail vehicle (usual range {lo}..{hi} {u}; \
                 wrong unit?)"
            ));
        } else if value < lo || value > hi {
            warnings.push(format!("{text} is outside the usual range {lo}..{hi} {u}"));
        }
    }
}

/// The coordinates an element acts along.
fn coordinates(e: &Element) -> Vec<&super::Coordinate> {
    match e {
        Element::Spring { deflection, .. }
        | Element::Damper { deflection, .. }
        | Element::CoulombFriction { deflection, .. }
        | Element::Clearance { deflection, .. }
        | Element::HardeningSpring { deflection, .. }
        | Element::CenterplateFriction { deflection, .. }
        | Element::SideBearings { deflection, .. } => vec![deflection],
        Element::WheelRail {
            lateral,
            yaw,
            torsion,
            ..
        } => {
            let mut v = vec![lateral, yaw];
            v.extend(torsion.as_ref());
            v
        }
    }
}

/// Check the plausibility of `model`: `Ok(warnings)` (each names the element or DOF, the
/// quantity, its value and unit and the usual range), or [`CoreError::InvalidModel`] listing
/// every impossible value (and a model without bodies or elements).
pub fn check_plausible(model: &Model) -> Result<Vec<String>> {
    let (mut errors, mut warnings) = (Vec::new(), Vec::new());
    if model.bodies.iter().all(|b| b.dofs.is_empty()) {
        errors.push("the model has no bodies with degrees of freedom".to_string());
    }
    if model.elements.is_empty() {
        errors.push(
            "the model has no elements (nothing connects the bodies to the track: every \
             result would be meaningless)"
                .to_string(),
        );
    }
    for body in &model.bodies {
        for dof in &body.dofs {
            let name = dof
                .name
                .clone()
                .unwrap_or_else(|| format!("{:?}", dof.kind).to_lowercase());
            let owner = format!("DOF {}.{name}", body.name);
            let range = match dof.kind {
                DofKind::Lateral | DofKind::Vertical | DofKind::Bending => &MASS,
                DofKind::Other => continue,
                _ => &MOMENT_OF_INERTIA,
            };
            range.check(&owner, dof.inertia, &mut errors, &mut warnings);
        }
    }
    for e in &model.elements {
        let owner = format!("element '{}'", e.name());
        let (err, warn) = (&mut errors, &mut warnings);
        // The coefficients of the coordinates (lever arms, ±1): beyond 1e4 the element's
        // stiffness times their square overflows into non-finite matrices.
        for coordinate in coordinates(e) {
            for (dof, c) in coordinate {
                let at = format!("{owner} (DOF {dof})");
                COORDINATE_COEFFICIENT.check(&at, c.abs(), err, warn);
            }
        }
        match e {
            Element::Spring { stiffness, .. } => STIFFNESS.check(&owner, *stiffness, err, warn),
            Element::Damper { damping, .. } => DAMPING.check(&owner, *damping, err, warn),
            Element::Clearance { stiffness, .. } | Element::HardeningSpring { stiffness, .. } => {
                STIFFNESS.check(&owner, *stiffness, err, warn)
            }
            Element::CenterplateFriction {
                friction_coefficient,
                radius,
                ..
            } => {
                FRICTION_COEFFICIENT.check(&owner, *friction_coefficient, err, warn);
                LENGTH.check(&owner, *radius, err, warn);
            }
            Element::SideBearings {
                friction_coefficient,
                arm,
                ..
            } => {
                FRICTION_COEFFICIENT.check(&owner, *friction_coefficient, err, warn);
                LENGTH.check(&owner, *arm, err, warn);
            }
            Element::WheelRail {
                creep,
                creep_scale,
                conicity,
                rolling_radius,
                contact_half_spacing,
                ..
            } => {
                ROLLING_RADIUS.check(&owner, *rolling_radius, err, warn);
                CONTACT_HALF_SPACING.check(&owner, *contact_half_spacing, err, warn);
                CONICITY.check(&owner, *conicity, err, warn);
                CREEP_SCALE.check(&owner, *creep_scale, err, warn);
                for f in [creep.f11, creep.f22] {
                    CREEP_COEFFICIENT.check(&owner, f, err, warn);
                }
            }
            _ => {}
        }
    }
    if errors.is_empty() {
        Ok(warnings)
    } else {
        Err(CoreError::InvalidModel(errors.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::tests::WHEELSET;

    fn model() -> Model {
        Model::from_toml(WHEELSET).unwrap()
    }

    fn wheel_rail(m: &mut Model) -> &mut Element {
        m.elements
            .iter_mut()
            .find(|e| matches!(e, Element::WheelRail { .. }))
            .unwrap()
    }

    #[test]
    fn a_plausible_model_passes_without_errors() {
        assert!(check_plausible(&model()).is_ok());
    }

    #[test]
    fn millimetres_for_metres_are_refused_naming_quantity_unit_and_range() {
        for (field, value) in [("rolling_radius", 457.2), ("contact_half_spacing", 746.0)] {
            let mut m = model();
            if let Element::WheelRail {
                rolling_radius,
                contact_half_spacing,
                ..
            } = wheel_rail(&mut m)
            {
                if field == "rolling_radius" {
                    *rolling_radius = value;
                } else {
                    *contact_half_spacing = value;
                }
            }
            let e = check_plausible(&m).unwrap_err().to_string();
            assert!(
                e.contains(field) && e.contains(" m ") && e.contains("usual range"),
                "{e}"
            );
        }
    }

    #[test]
    fn an_unusual_value_warns_and_an_empty_model_is_refused() {
        let mut m = model();
        if let Element::WheelRail { rolling_radius, .. } = wheel_rail(&mut m) {
            *rolling_radius = 0.8;
        }
        let w = check_plausible(&m).unwrap();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("rolling_radius = 0.8 m"), "{w:?}");
        let mut empty = model();
        empty.elements.clear();
        let e = check_plausible(&empty).unwrap_err().to_string();
        assert!(e.contains("no elements"), "{e}");
    }

    #[test]
    fn absurd_masses_and_stiffnesses_are_refused() {
        let mut m = model();
        m.bodies[0].dofs[0].inertia = 1e12;
        assert!(check_plausible(&m).unwrap_err().to_string().contains("kg"));
        let mut m = model();
        m.elements.push(Element::Spring {
            name: "absurd".into(),
            deflection: [("x".to_string(), 1.0)].into_iter().collect(),
            stiffness: 1e20,
        });
        let e = check_plausible(&m).unwrap_err().to_string();
        assert!(
            e.contains("element 'absurd': stiffness = 100000000000000000000 N/m"),
            "{e}"
        );
    }
}
