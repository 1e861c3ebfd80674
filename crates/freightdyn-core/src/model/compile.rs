//! Compilation of a model description: validation, DOF numbering, coordinates resolved to DOF
//! indices, the mass matrix. The result, [`CompiledModel`], is what every analysis consumes.

use super::CreepCoefficients;
use super::{check, invalid, Coordinate, Element, Model};
use crate::elements::scalar::{FrictionSurface, NormalLoad};
use crate::elements::wheel_rail::{WheelRailLaw, WheelRailParams};
use crate::elements::ScalarLaw;
use crate::error::Result;
use std::collections::HashMap;

/// A coordinate resolved to DOF indices.
pub type Sparse = Vec<(usize, f64)>;

/// What an element contributes, with coordinates resolved to DOF indices.
#[derive(Debug, Clone, PartialEq)]
pub enum Resolved {
    /// A one-coordinate element.
    Scalar {
        /// Deflection coordinate.
        coordinate: Sparse,
        /// Its force law.
        law: ScalarLaw,
    },
    /// The wheel/rail element.
    WheelRail {
        /// Lateral coordinate.
        lateral: Sparse,
        /// Yaw coordinate.
        yaw: Sparse,
        /// Relative wheel rotation coordinate, if modelled.
        torsion: Option<Sparse>,
        /// Longitudinal position of the axle, positive forward \[m\].
        position: f64,
        /// The element: its linear parameters (creep scale applied; the geometry numbers are
        /// replaced by describing functions of its tables when it has them), its geometry and
        /// its nonlinear force law.
        element: Box<WheelRailLaw>,
    },
}

/// A validated model with DOFs numbered and coordinates resolved: what the analyses consume.
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledModel {
    /// DOF names in matrix order.
    pub dof_names: Vec<String>,
    /// Mass matrix, row-major n×n.
    pub mass: Vec<f64>,
    /// Element names, in the order of `elements`.
    pub element_names: Vec<String>,
    /// Resolved elements.
    pub elements: Vec<Resolved>,
}

impl Model {
    /// Validate and number the DOFs, resolve every coordinate, build the mass matrix.
    pub fn compile(&self) -> Result<CompiledModel> {
        let mut dof_names = Vec::new();
        let mut inertia = Vec::new();
        let mut index: HashMap<String, usize> = HashMap::new();
        let mut body_names = std::collections::HashSet::new();
        for body in &self.bodies {
            if body.name.is_empty() || !body_names.insert(body.name.as_str()) {
                return Err(invalid(format!(
                    "body name {:?} is empty or used twice",
                    body.name
                )));
            }
            for dof in &body.dofs {
                let local = dof
                    .name
                    .clone()
                    .unwrap_or_else(|| dof.kind.as_str().to_string());
                let full = format!("{}.{}", body.name, local);
                let m = dof.inertia;
                if !(m.is_finite() && m > 0.0) {
                    return Err(invalid(format!(
                        "DOF {full}: inertia = {m} must be finite and > 0"
                    )));
                }
                if index.insert(full.clone(), dof_names.len()).is_some() {
                    return Err(invalid(format!(
                        "DOF {full} is defined twice (give it a name)"
                    )));
                }
                dof_names.push(full);
                inertia.push(m);
            }
        }
        let n = dof_names.len();
        if n == 0 {
            return Err(invalid("the model has no degrees of freedom"));
        }
        let mut mass = vec![0.0; n * n];
        for (i, m) in inertia.iter().enumerate() {
            mass[i * n + i] = *m;
        }
        let lookup = |name: &str, context: &str| -> Result<usize> {
            index
                .get(name)
                .copied()
                .ok_or_else(|| invalid(format!("{context}: unknown DOF {name:?}")))
        };
        for c in &self.mass_coupling {
            let (a, b) = (
                lookup(&c.a, "mass coupling")?,
                lookup(&c.b, "mass coupling")?,
            );
            if a == b {
                return Err(invalid(format!("mass coupling {} with itself", c.a)));
            }
            let v = check(&format!("mass coupling {}–{}", c.a, c.b), c.value, false)?;
            mass[a * n + b] += v;
            mass[b * n + a] += v;
        }
        let resolve = |coord: &Coordinate, context: &str| -> Result<Sparse> {
            let mut out = Vec::with_capacity(coord.len());
            for (name, c) in coord {
                let i = lookup(name, context)?;
                let c = check(&format!("{context}: coefficient of {name}"), *c, false)?;
                if c != 0.0 {
                    out.push((i, c));
                }
            }
            if out.is_empty() {
                return Err(invalid(format!(
                    "{context}: the coordinate has no non-zero term"
                )));
            }
            Ok(out)
        };
        let mut element_names = Vec::new();
        let mut seen = std::collections::HashSet::new();
        let mut elements = Vec::new();
        for e in &self.elements {
            let name = e.name();
            if name.is_empty() || !seen.insert(name.to_string()) {
                return Err(invalid(format!(
                    "element name {name:?} is empty or used twice"
                )));
            }
            let ctx = format!("element {name}");
            let p = |field: &str, v: f64| check(&format!("{ctx}: {field}"), v, true);
            let resolved = match e {
                Element::Spring {
                    deflection,
                    stiffness,
                    ..
                } => Resolved::Scalar {
                    coordinate: resolve(deflection, &ctx)?,
                    law: ScalarLaw::Spring(p("stiffness", *stiffness)?),
                },
                Element::Damper {
                    deflection,
                    damping,
                    ..
                } => Resolved::Scalar {
                    coordinate: resolve(deflection, &ctx)?,
                    law: ScalarLaw::Damper(p("damping", *damping)?),
                },
                Element::CoulombFriction {
                    deflection,
                    break_out,
                    stick_stiffness,
                    load,
                    ..
                } => {
                    let load = match load {
                        None => None,
                        Some(l) => Some(NormalLoad {
                            friction_coefficient: p(
                                "load.friction_coefficient",
                                l.friction_coefficient,
                            )?,
                            static_load: p("load.static_load", l.static_load)?,
                            coordinate: if l.coordinate.is_empty() {
                                Vec::new()
                            } else {
                                resolve(&l.coordinate, &format!("{ctx} (load)"))?
                            },
                            stiffness: check(
                                &format!("{ctx}: load.stiffness"),
                                l.stiffness,
                                false,
                            )?,
                        }),
                    };
                    let surface = FrictionSurface {
                        break_out: p("break_out", *break_out)?,
                        load,
                    };
                    Resolved::Scalar {
                        coordinate: resolve(deflection, &ctx)?,
                        law: friction_law(surface, *stick_stiffness, &ctx)?,
                    }
                }
                Element::Clearance {
                    deflection,
                    gap,
                    stiffness,
                    ..
                } => Resolved::Scalar {
                    coordinate: resolve(deflection, &ctx)?,
                    law: ScalarLaw::Clearance(p("gap", *gap)?, p("stiffness", *stiffness)?),
                },
                Element::HardeningSpring {
                    deflection,
                    stiffness,
                    cubic,
                    ..
                } => Resolved::Scalar {
                    coordinate: resolve(deflection, &ctx)?,
                    law: ScalarLaw::Hardening(p("stiffness", *stiffness)?, p("cubic", *cubic)?),
                },
                Element::CenterplateFriction {
                    deflection,
                    friction_coefficient,
                    load,
                    radius,
                    stick_stiffness,
                    ..
                } => {
                    let f = 2.0 / 3.0
                        * p("friction_coefficient", *friction_coefficient)?
                        * p("load", *load)?
                        * p("radius", *radius)?;
                    Resolved::Scalar {
                        coordinate: resolve(deflection, &ctx)?,
                        law: friction_law(FrictionSurface::constant(f), *stick_stiffness, &ctx)?,
                    }
                }
                Element::SideBearings {
                    deflection,
                    friction_coefficient,
                    preload,
                    arm,
                    stick_stiffness,
                    ..
                } => {
                    let f = 2.0
                        * p("friction_coefficient", *friction_coefficient)?
                        * p("preload", *preload)?
                        * p("arm", *arm)?;
                    Resolved::Scalar {
                        coordinate: resolve(deflection, &ctx)?,
                        law: friction_law(FrictionSurface::constant(f), *stick_stiffness, &ctx)?,
                    }
                }
                Element::WheelRail {
                    lateral,
                    yaw,
                    torsion,
                    creep,
                    creep_scale,
                    conicity,
                    rolling_radius,
                    contact_half_spacing,
                    gravitational_stiffness,
                    gravitational_yaw_stiffness,
                    contact_angle_slope,
                    roll_slope,
                    geometry,
                    contact,
                    position,
                    ..
                } => {
                    let position = check(&format!("{ctx}: position"), *position, false)?;
                    let s = p("creep_scale", *creep_scale)?;
                    let r0 = p("rolling_radius", *rolling_radius)?;
                    let l = p("contact_half_spacing", *contact_half_spacing)?;
                    if r0 == 0.0 || l == 0.0 {
                        return Err(invalid(format!(
                            "{ctx}: rolling_radius and contact_half_spacing must be > 0"
                        )));
                    }
                    let params = WheelRailParams {
                        creep: CreepCoefficients {
                            f11: s * p("f11", creep.f11)?,
                            f22: s * p("f22", creep.f22)?,
                            f23: s * check(&format!("{ctx}: f23"), creep.f23, false)?,
                            f33: s * p("f33", creep.f33)?,
                        },
                        conicity: check(&format!("{ctx}: conicity"), *conicity, false)?,
                        rolling_radius: r0,
                        contact_half_spacing: l,
                        gravitational_stiffness: check(
                            &format!("{ctx}: gravitational_stiffness"),
                            *gravitational_stiffness,
                            false,
                        )?,
                        gravitational_yaw_stiffness: check(
                            &format!("{ctx}: gravitational_yaw_stiffness"),
                            *gravitational_yaw_stiffness,
                            false,
                        )?,
                        contact_angle_slope: check(
                            &format!("{ctx}: contact_angle_slope"),
                            *contact_angle_slope,
                            false,
                        )?,
                        roll_slope: check(&format!("{ctx}: roll_slope"), *roll_slope, false)?,
                    };
                    if let Some(g) = geometry {
                        g.validate(&ctx)?;
                        if params.conicity != 0.0
                            || params.gravitational_stiffness != 0.0
                            || params.contact_angle_slope != 0.0
                            || params.roll_slope != 0.0
                        {
                            return Err(invalid(format!(
                                "{ctx}: with tabulated geometry, conicity, gravitational_stiffness, \
                                 contact_angle_slope and roll_slope come from its describing \
                                 functions and must be left at 0"
                            )));
                        }
                    }
                    Resolved::WheelRail {
                        lateral: resolve(lateral, &format!("{ctx} (lateral)"))?,
                        yaw: resolve(yaw, &format!("{ctx} (yaw)"))?,
                        torsion: match torsion {
                            Some(t) => Some(resolve(t, &format!("{ctx} (torsion)"))?),
                            None => None,
                        },
                        position,
                        element: Box::new(WheelRailLaw::new(
                            params,
                            geometry.clone(),
                            contact.as_deref(),
                            s,
                            &ctx,
                        )?),
                    }
                }
            };
            element_names.push(name.to_string());
            elements.push(resolved);
        }
        Ok(CompiledModel {
            dof_names,
            mass,
            element_names,
            elements,
        })
    }
}

/// A rigid slider, or a Jenkins element when a stick stiffness is given (which must be > 0).
fn friction_law(surface: FrictionSurface, stick: Option<f64>, ctx: &str) -> Result<ScalarLaw> {
    Ok(match stick {
        None => ScalarLaw::Coulomb(surface),
        Some(k) => {
            let k = check(&format!("{ctx}: stick_stiffness"), k, true)?;
            if k == 0.0 {
                return Err(invalid(format!(
                    "{ctx}: stick_stiffness must be > 0 (leave it out for a rigid slider)"
                )));
            }
            ScalarLaw::Jenkins(k, surface)
        }
    })
}
