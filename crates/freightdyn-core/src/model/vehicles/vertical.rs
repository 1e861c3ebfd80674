//! The linear vertical check model of a freight car (the report validated the spectral approach
//! on the vertical dynamics before the lateral: chapter 2, "vertical TDOP" comparison): car-body
//! bounce and pitch and the bounce of each truck's unsprung mass (side frames and wheelsets),
//! with the trucks' spring nests and wedge friction between them and each wheelset on a vertical
//! track spring.
//!
//! From the freight-car parameters ([`FreightCarParams`], the presets' numbers):
//!
//! * the spring nests: the vertical stiffness of one truck is the roll stiffness over d_sf²
//!   (two nests at ±d_sf, k_roll = 2·k_nest·d_sf²), at the truck centres ±L under the body;
//! * the wedges: the roll break-out moment M of the wedges is 2·F_side·d_sf, so the bounce
//!   break-out of one truck is M/d_sf, with the roll stick stiffness scaled the same way (a
//!   Coulomb element, linearised by its describing function at the linearisation amplitude);
//! * the car body: mass with lading and bolsters; its pitch inertia, which the lateral parameter
//!   sets lack, is taken equal to the yaw inertia (a long body whose mass lies near its floor —
//!   an assumption, overridable in [`VerticalParams`]);
//! * the unsprung mass of a truck: two side frames and two wheelsets;
//! * the track: a vertical spring and damper per wheelset (rail, pad, ballast in series with the
//!   Hertz contact) — typical values, not from the report, in [`VerticalParams`].
//!
//! The wheelsets' track springs are the model's profile contacts: their deflection is the truck
//! bounce minus the rail's vertical position at the axle (truck centre ± b), which
//! [`crate::analysis::response`] applies with each axle's delay.

use super::build::{coord, Builder};
use super::FreightCarParams;
use crate::analysis::response::ProfileContact;
use crate::error::{CoreError, Result};
use crate::model::{DofKind, Model};
use serde::{Deserialize, Serialize};

/// Vertical numbers the lateral parameter sets do not carry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerticalParams {
    /// Car-body pitch inertia \[kg·m²\]; `None` takes the body's yaw inertia.
    #[serde(default)]
    pub pitch_inertia: Option<f64>,
    /// Vertical track stiffness under one wheelset (both rails) \[N/m\].
    pub track_stiffness: f64,
    /// Vertical track damping under one wheelset \[N·s/m\].
    pub track_damping: f64,
}

impl Default for VerticalParams {
    /// 150 MN/m and 100 kN·s/m per wheelset: the order of ballasted track with wood ties
    /// (rail support stiffness ~75 MN/m per rail), assumed.
    fn default() -> Self {
        VerticalParams {
            pitch_inertia: None,
            track_stiffness: 1.5e8,
            track_damping: 1.0e5,
        }
    }
}

/// A vertical car model and its profile contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalCar {
    /// The model: DOFs `body.vertical`, `body.pitch`, `front_truck.vertical`,
    /// `rear_truck.vertical` (z down, pitch lowering the front).
    pub model: Model,
    /// The four wheelsets' track springs with their axle positions \[m\].
    pub profile_contacts: Vec<ProfileContact>,
}

/// Names of the built-in vertical models (the freight cars' names with `-vertical`).
pub const VERTICAL_VEHICLES: [&str; 2] = ["ln-hopper-vertical", "flat-car-vertical"];

/// Build the vertical model of freight car `p` with the vertical numbers `v`.
///
/// # Errors
/// [`CoreError::InvalidModel`] for non-positive masses, stiffnesses or spacings.
pub fn vertical_car(p: &FreightCarParams, v: &VerticalParams) -> Result<VerticalCar> {
    let tr = &p.truck;
    let d = tr.side_frame_half_spacing;
    let l = p.body.truck_half_spacing;
    let b = tr.half_wheelbase;
    let pitch = v.pitch_inertia.unwrap_or(p.body.yaw_inertia);
    for (what, x) in [
        ("truck.side_frame_half_spacing", d),
        ("body.truck_half_spacing", l),
        ("truck.half_wheelbase", b),
        ("pitch_inertia", pitch),
        ("track_stiffness", v.track_stiffness),
        ("truck.roll_stiffness", tr.roll_stiffness),
    ] {
        if !(x.is_finite() && x > 0.0) {
            return Err(CoreError::InvalidModel(format!(
                "vertical model of {}: {what} = {x} must be finite and > 0",
                p.name
            )));
        }
    }
    if !(v.track_damping.is_finite() && v.track_damping >= 0.0) {
        return Err(CoreError::InvalidModel(format!(
            "vertical model of {}: track_damping = {} N·s/m must be finite and >= 0",
            p.name, v.track_damping
        )));
    }
    let mut m = Builder::new(
        format!("{}/vertical", p.name),
        format!(
            "linear vertical model (body bounce and pitch, truck bounce) of {}",
            p.description
        ),
    );
    m.body(
        "body",
        &[(DofKind::Vertical, p.body.mass), (DofKind::Pitch, pitch)],
    );
    let unsprung = 2.0 * tr.side_frame_mass + 2.0 * p.wheelset.mass;
    let k = tr.roll_stiffness / (d * d);
    let mut contacts = Vec::new();
    for (t, x) in [("front_truck", l), ("rear_truck", -l)] {
        m.body(t, &[(DofKind::Vertical, unsprung)]);
        let deflection = coord(&[
            (&format!("{t}.vertical"), 1.0),
            ("body.vertical", -1.0),
            ("body.pitch", -x),
        ]);
        m.spring(&format!("{t}.springs"), deflection.clone(), k);
        if tr.roll_friction > 0.0 {
            m.friction(
                &format!("{t}.wedges"),
                deflection,
                tr.roll_friction / d,
                tr.roll_stick_stiffness / (d * d),
                None,
            );
        }
        for (axle, s) in [("leading", 1.0), ("trailing", -1.0)] {
            let name = format!("{t}.{axle}_track");
            let c = coord(&[(&format!("{t}.vertical"), 1.0)]);
            m.spring(&name, c, v.track_stiffness);
            if v.track_damping > 0.0 {
                m.damper(
                    &format!("{t}.{axle}_track_damping"),
                    coord(&[(&format!("{t}.vertical"), 1.0)]),
                    v.track_damping,
                );
                contacts.push(ProfileContact {
                    element: format!("{t}.{axle}_track_damping"),
                    position: x + s * b,
                });
            }
            contacts.push(ProfileContact {
                element: name,
                position: x + s * b,
            });
        }
    }
    Ok(VerticalCar {
        model: m.model,
        profile_contacts: contacts,
    })
}

/// A built-in vertical model by name (`"ln-hopper-vertical"` 1–8, `"flat-car-vertical"` 1–2)
/// with the default [`VerticalParams`].
///
/// # Errors
/// [`CoreError::InvalidArgument`] for an unknown name or configuration.
pub fn vertical_vehicle(name: &str, config: u32) -> Result<VerticalCar> {
    let Some(base) = name.strip_suffix("-vertical") else {
        return Err(CoreError::InvalidArgument(format!(
            "unknown vertical model {name:?}; built-in: {}",
            VERTICAL_VEHICLES.join(", ")
        )));
    };
    if !VERTICAL_VEHICLES.contains(&name) {
        return Err(CoreError::InvalidArgument(format!(
            "unknown vertical model {name:?}; built-in: {}",
            VERTICAL_VEHICLES.join(", ")
        )));
    }
    vertical_car(
        &super::car_params(base, config)?,
        &VerticalParams::default(),
    )
}
