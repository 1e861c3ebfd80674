//! The report's hierarchy of lateral freight-car models (Table 2-1) and the flexible wheelset.
//!
//! After Law & Cooperrider (FRA/ORD-81/47, Table 2-1):
//!
//! | model | degrees of freedom |
//! |---|---|
//! | `5dof` | half car: one roller-bearing truck (lateral, yaw, warp); half car body (lateral, roll) |
//! | `9dof` | full car: two roller-bearing trucks (lateral, yaw, warp); body (lateral, yaw, roll) |
//! | `11dof` | half car: one generalized truck (each wheelset lateral, yaw, axle torsion; frame lateral, warp, yaw); half body (lateral, roll) |
//! | `17dof` | full car: two generalized trucks (each wheelset lateral, yaw; frame lateral, warp, yaw); body (lateral, yaw, roll) |
//! | `19dof` | 17 DOF with a two-mass car body: lateral, yaw, roll, lateral bending, torsion |
//! | `23dof` | 19 DOF plus axle torsion of all four wheelsets |
//!
//! Kinematics (x forward, y right, z down, ψ nose-right, φ right side down; `docs/conventions.md`):
//!
//! * **Roller-bearing truck** (5, 9 DOF): the wheelsets are held square in the side frames; a
//!   wheelset at x = ±b in the truck has lateral y_t ± b·ψ_t and yaw ψ_t + θ, where θ is the truck
//!   warp (the side frames translating longitudinally against each other). Warp inertia: both
//!   wheelsets' yaw inertia plus the side frames' longitudinal mass at ±d_sf, with the same
//!   coupling to the truck yaw.
//! * **Generalized truck** (11, 17, 19, 23 DOF): each wheelset has its own lateral and yaw, tied to
//!   the frame by primary lateral and yaw stiffnesses on y_w − y_f − x_w·ψ_f and ψ_w − ψ_f − θ_f.
//!   As those stiffnesses grow it becomes the roller-bearing truck.
//! * **Truck to car body**: the bolster moves with the body laterally; the lateral suspension
//!   (side-frame swing and spring-nest shear, with the friction wedges) acts on
//!   y_body(x_t) − h·φ_body − y_truck, with h the depth of the centerplate below the body's centre
//!   of gravity. The centerplate friction moment and the side bearings act on the relative yaw
//!   ψ_body − ψ_truck; the spring nests' roll stiffness on the body roll. The spring nest of the
//!   right side (at +d_sf) is compressed by d_sf·φ under the body roll φ at the truck, the left
//!   one extended by the same: this is the coordinate a load-dependent wedge break-out follows.
//! * **Two-mass car body** (19, 23 DOF): two halves hinged at the body centre, each of mass m/2 with
//!   its centre at ±a; coordinates y (hinge), ψ (mean yaw), φ (mean roll), β (bending:
//!   ψ_front = ψ + β, ψ_rear = ψ − β) and τ (torsion: φ_front = φ + τ, φ_rear = φ − τ). Bending and
//!   torsion springs act on the halves' relative yaw 2β and relative roll 2τ.
//! * **Axle torsion**: the wheels' relative rotation ϑ (right wheel +ϑ/2), generalised inertia
//!   I_wy/2 with I_wy the polar inertia of one wheel, axle torsional stiffness on ϑ.

use super::build::{coord, coord_owned, Builder, Contact};
use super::params::{FreightCarParams, TruckParams, WheelsetParams};
use crate::error::{CoreError, Result};
use crate::model::{Coordinate, CreepCoefficients, DofKind, FrictionLoad, Model};

/// Standard gravity g \[m/s²\] (the centerplate load is half the body weight).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The model names of Table 2-1 and their degrees of freedom.
pub const MODELS: [(&str, usize); 6] = [
    ("5dof", 5),
    ("9dof", 9),
    ("11dof", 11),
    ("17dof", 17),
    ("19dof", 19),
    ("23dof", 23),
];

/// The static load of one axle of a four-axle car on the rails W \[N\]: a quarter of the body
/// (bolsters and lading included), one truck's side frame per axle, the wheelset itself. The
/// wheel/rail element takes it as its `contact.axle_load`, so a cross-level θ = c/(2l) pushes
/// each wheelset towards the low rail with W·sin θ (`elements::wheel_rail::law`).
pub fn axle_load(p: &FreightCarParams) -> f64 {
    STANDARD_GRAVITY * (0.25 * p.body.mass + p.truck.side_frame_mass + p.wheelset.mass)
}

fn contact(ws: &WheelsetParams, axle_load: Option<f64>) -> Contact<'_> {
    Contact {
        creep: CreepCoefficients {
            f11: ws.f11,
            f22: ws.f22,
            f23: ws.f23,
            f33: ws.f33,
        },
        creep_scale: ws.creep_scale,
        conicity: ws.conicity,
        rolling_radius: ws.rolling_radius,
        contact_half_spacing: ws.contact_half_spacing,
        gravitational_stiffness: ws.gravitational_stiffness,
        gravitational_yaw_stiffness: ws.gravitational_yaw_stiffness,
        contact_angle_slope: ws.contact_angle_slope,
        roll_slope: ws.roll_slope,
        geometry: ws.geometry.as_ref(),
        axle_load,
        saturation: None,
    }
}

fn axle_torsion(m: &mut Builder, body: &str, ws: &WheelsetParams) -> Coordinate {
    let dof = format!("{body}.axle_torsion");
    m.spring(
        &format!("{body}.axle"),
        coord(&[(&dof, 1.0)]),
        ws.axle_torsional_stiffness,
    );
    coord(&[(&dof, 1.0)])
}

fn warp(m: &mut Builder, t: &str, tr: &TruckParams) {
    let d = coord(&[(&format!("{t}.warp"), 1.0)]);
    m.spring(&format!("{t}.warp_stiffness"), d.clone(), tr.warp_stiffness);
    if tr.warp_friction > 0.0 {
        m.friction(
            &format!("{t}.warp_friction"),
            d,
            tr.warp_friction,
            tr.warp_stick_stiffness,
            None,
        );
    }
}

/// Truck body `t` with lateral, yaw, warp; wheelsets held square in the side frames.
/// `xt` is the truck centre's longitudinal position in the car, positive forward \[m\].
fn roller_bearing_truck(m: &mut Builder, t: &str, xt: f64, p: &FreightCarParams) -> Result<()> {
    let (ws, tr) = (&p.wheelset, &p.truck);
    let (b, d) = (tr.half_wheelbase, tr.side_frame_half_spacing);
    let warp_coupling = 2.0 * ws.yaw_inertia + 2.0 * tr.side_frame_mass * d * d;
    m.body(
        t,
        &[
            (DofKind::Lateral, 2.0 * ws.mass + 2.0 * tr.side_frame_mass),
            (
                DofKind::Yaw,
                2.0 * (ws.yaw_inertia + ws.mass * b * b) + tr.frame_yaw_inertia,
            ),
            (DofKind::Warp, warp_coupling),
        ],
    );
    let (lat, yaw, wrp) = (
        format!("{t}.lateral"),
        format!("{t}.yaw"),
        format!("{t}.warp"),
    );
    m.couple(&yaw, &wrp, warp_coupling);
    let c = contact(ws, Some(axle_load(p)));
    for (label, x) in [("leading", b), ("trailing", -b)] {
        m.wheel_rail(
            &format!("{t}.{label}_contact"),
            coord(&[(&lat, 1.0), (&yaw, x)]),
            coord(&[(&yaw, 1.0), (&wrp, 1.0)]),
            None,
            xt + x,
            &c,
        )?;
    }
    warp(m, t, tr);
    Ok(())
}

/// Frame `t` (lateral, yaw, warp) and two wheelsets with their own lateral, yaw (and torsion).
/// `xt` is the truck centre's longitudinal position in the car, positive forward \[m\].
fn generalized_truck(
    m: &mut Builder,
    t: &str,
    xt: f64,
    p: &FreightCarParams,
    torsion: bool,
) -> Result<()> {
    let (ws, tr) = (&p.wheelset, &p.truck);
    let (b, d) = (tr.half_wheelbase, tr.side_frame_half_spacing);
    let warp_inertia = 2.0 * tr.side_frame_mass * d * d;
    m.body(
        t,
        &[
            (DofKind::Lateral, 2.0 * tr.side_frame_mass),
            (DofKind::Yaw, tr.frame_yaw_inertia),
            (DofKind::Warp, warp_inertia),
        ],
    );
    let (lat, yaw, wrp) = (
        format!("{t}.lateral"),
        format!("{t}.yaw"),
        format!("{t}.warp"),
    );
    m.couple(&yaw, &wrp, warp_inertia);
    let c = contact(ws, Some(axle_load(p)));
    for (label, x) in [("leading", b), ("trailing", -b)] {
        let w = format!("{t}.{label}_wheelset");
        let mut dofs = vec![(DofKind::Lateral, ws.mass), (DofKind::Yaw, ws.yaw_inertia)];
        if torsion {
            dofs.push((DofKind::AxleTorsion, 0.5 * ws.wheel_polar_inertia));
        }
        m.body(&w, &dofs);
        let tors = torsion.then(|| axle_torsion(m, &w, ws));
        let (wl, wy) = (format!("{w}.lateral"), format!("{w}.yaw"));
        m.wheel_rail(
            &format!("{w}.contact"),
            coord(&[(&wl, 1.0)]),
            coord(&[(&wy, 1.0)]),
            tors,
            xt + x,
            &c,
        )?;
        m.spring(
            &format!("{w}.primary_lateral"),
            coord(&[(&wl, 1.0), (&lat, -1.0), (&yaw, -x)]),
            tr.primary_lateral_stiffness,
        );
        m.spring(
            &format!("{w}.primary_yaw"),
            coord(&[(&wy, 1.0), (&yaw, -1.0), (&wrp, -1.0)]),
            tr.primary_yaw_stiffness,
        );
    }
    warp(m, t, tr);
    Ok(())
}

fn body_rigid(m: &mut Builder, p: &FreightCarParams, half: bool) {
    let bd = &p.body;
    if half {
        m.body(
            "body",
            &[
                (DofKind::Lateral, 0.5 * bd.mass),
                (DofKind::Roll, 0.5 * bd.roll_inertia),
            ],
        );
    } else {
        m.body(
            "body",
            &[
                (DofKind::Lateral, bd.mass),
                (DofKind::Yaw, bd.yaw_inertia),
                (DofKind::Roll, bd.roll_inertia),
            ],
        );
    }
}

fn body_two_mass(m: &mut Builder, p: &FreightCarParams) -> Result<()> {
    let bd = &p.body;
    let (mh, a) = (0.5 * bd.mass, bd.half_mass_offset);
    let ihz = 0.5 * bd.yaw_inertia - mh * a * a;
    if ihz <= 0.0 {
        return Err(CoreError::InvalidArgument(format!(
            "half_mass_offset a = {a} m is too large for the body yaw inertia {} kg·m²: need \
             I_z > 2·(m/2)·a²",
            bd.yaw_inertia
        )));
    }
    m.body(
        "body",
        &[
            (DofKind::Lateral, bd.mass),
            (DofKind::Yaw, bd.yaw_inertia),
            (DofKind::Roll, bd.roll_inertia),
            (DofKind::Bending, 2.0 * (mh * a * a + ihz)),
            (DofKind::Torsion, bd.roll_inertia),
        ],
    );
    m.couple("body.lateral", "body.bending", 2.0 * mh * a);
    m.spring(
        "body.bending_stiffness",
        coord(&[("body.bending", 2.0)]),
        bd.bending_stiffness,
    );
    m.spring(
        "body.torsional_stiffness",
        coord(&[("body.torsion", 2.0)]),
        bd.torsional_stiffness,
    );
    Ok(())
}

/// Lateral (at the centerplate), yaw and roll coordinates of the body above a truck at x.
fn body_point(
    p: &FreightCarParams,
    x: f64,
    half: bool,
    two_mass: bool,
) -> (Coordinate, Coordinate, Coordinate) {
    let h = p.body.centerplate_depth;
    let sign = if x >= 0.0 { 1.0 } else { -1.0 };
    let mut lateral = coord(&[("body.lateral", 1.0), ("body.roll", -h)]);
    let mut yaw = Coordinate::new();
    let mut roll = coord(&[("body.roll", 1.0)]);
    if !half {
        lateral.insert("body.yaw".into(), x);
        yaw.insert("body.yaw".into(), 1.0);
    }
    if two_mass {
        lateral.insert("body.bending".into(), x.abs());
        lateral.insert("body.torsion".into(), -h * sign);
        yaw.insert("body.bending".into(), sign);
        roll.insert("body.torsion".into(), sign);
    }
    (lateral, yaw, roll)
}

fn scaled(c: &Coordinate, s: f64) -> Coordinate {
    coord_owned(c.iter().map(|(k, v)| (k.clone(), s * v)).collect())
}

/// Lateral suspension, roll support, centerplate and side bearings between body and truck `t`.
fn connect(m: &mut Builder, t: &str, p: &FreightCarParams, x: f64, half: bool, two_mass: bool) {
    let tr = &p.truck;
    let (lateral, yaw, roll) = body_point(p, x, half, two_mass);
    let mut d_lat = lateral;
    d_lat.insert(format!("{t}.lateral"), -1.0);
    m.spring(
        &format!("{t}.lateral_stiffness"),
        d_lat.clone(),
        tr.lateral_stiffness,
    );
    if tr.lateral_friction_coefficient > 0.0 {
        // One wedge pair per side, each with half the constant break-out and the load of its own
        // side's wedges; the right nest (at +d_sf) is compressed by d_sf·φ, the left extended.
        let d = tr.side_frame_half_spacing;
        let nest = tr.roll_stiffness / (2.0 * d * d); // vertical stiffness of one side's nest [N/m]
        for (side, s) in [("right", 1.0), ("left", -1.0)] {
            m.friction(
                &format!("{t}.lateral_friction_{side}"),
                d_lat.clone(),
                0.5 * tr.lateral_friction,
                0.5 * tr.lateral_stick_stiffness,
                Some(FrictionLoad {
                    friction_coefficient: tr.lateral_friction_coefficient,
                    static_load: tr.lateral_wedge_load,
                    coordinate: scaled(&roll, s * d),
                    stiffness: tr.lateral_wedge_load_share * nest,
                }),
            );
        }
    } else if tr.lateral_friction > 0.0 {
        m.friction(
            &format!("{t}.lateral_friction"),
            d_lat.clone(),
            tr.lateral_friction,
            tr.lateral_stick_stiffness,
            None,
        );
    }
    if tr.lateral_damping > 0.0 {
        m.damper(&format!("{t}.lateral_damping"), d_lat, tr.lateral_damping);
    }
    m.spring(
        &format!("{t}.roll_stiffness"),
        roll.clone(),
        tr.roll_stiffness,
    );
    if tr.roll_friction > 0.0 {
        m.friction(
            &format!("{t}.roll_friction"),
            roll,
            tr.roll_friction,
            tr.roll_stick_stiffness,
            None,
        );
    }
    let mut d_yaw = yaw;
    d_yaw.insert(format!("{t}.yaw"), -1.0);
    let load = 0.5 * p.body.mass * STANDARD_GRAVITY;
    if tr.centerplate_friction > 0.0 {
        m.centerplate(
            &format!("{t}.centerplate"),
            d_yaw.clone(),
            tr.centerplate_friction,
            load,
            tr.centerplate_radius,
            tr.centerplate_stick_stiffness,
        );
    }
    if tr.side_bearing_preload > 0.0 && tr.side_bearing_friction > 0.0 {
        m.side_bearings(
            &format!("{t}.side_bearings"),
            d_yaw,
            tr.side_bearing_friction,
            tr.side_bearing_preload,
            tr.side_bearing_arm,
            tr.side_bearing_stick_stiffness,
        );
    }
}

/// Build one of the report's models (`"5dof"`, `"9dof"`, ..., `"23dof"`) of a freight car.
///
/// # Errors
/// [`CoreError::InvalidArgument`] for an unknown model name or a two-mass body whose half-mass
/// offset is too large for its yaw inertia.
pub fn build_car(p: &FreightCarParams, model: &str) -> Result<Model> {
    let Some(&(_, dof)) = MODELS.iter().find(|(n, _)| *n == model) else {
        return Err(CoreError::InvalidArgument(format!(
            "unknown model {model:?}; choose one of {}",
            MODELS.map(|m| m.0).join(", ")
        )));
    };
    let half = matches!(dof, 5 | 11);
    let generalized = matches!(dof, 11 | 17 | 19 | 23);
    let two_mass = matches!(dof, 19 | 23);
    let torsion = matches!(dof, 11 | 23);
    let mut m = Builder::new(
        format!("{}/{dof}dof", p.name),
        format!("{dof} DOF lateral model of {}", p.description),
    );
    if two_mass {
        body_two_mass(&mut m, p)?;
    } else {
        body_rigid(&mut m, p, half);
    }
    let l = p.body.truck_half_spacing;
    let trucks: Vec<(&str, f64)> = if half {
        vec![("truck", 0.0)]
    } else {
        vec![("front_truck", l), ("rear_truck", -l)]
    };
    for (t, x) in trucks {
        if generalized {
            generalized_truck(&mut m, t, x, p, torsion)?;
        } else {
            roller_bearing_truck(&mut m, t, x, p)?;
        }
        connect(&mut m, t, p, x, half, two_mass);
    }
    Ok(m.model)
}

/// The report's 3-DOF flexible wheelset (Figure 3-1): lateral, yaw and the wheels' relative
/// rotation, restrained to a frame moving at V by a lateral spring `lateral_stiffness` \[N/m\] and a
/// yaw spring `yaw_stiffness` \[N·m/rad\]; the axle's torsional stiffness is
/// `ws.axle_torsional_stiffness` (0 gives independently rotating wheels).
///
/// # Errors
/// [`CoreError::InvalidModel`] if the wheel/rail element cannot be formed.
pub fn flexible_wheelset(
    ws: &WheelsetParams,
    lateral_stiffness: f64,
    yaw_stiffness: f64,
    name: &str,
) -> Result<Model> {
    let mut m = Builder::new(
        name,
        "Wheelset with lateral, yaw and relative wheel rotation (axle torsion)",
    );
    m.body(
        "wheelset",
        &[
            (DofKind::Lateral, ws.mass),
            (DofKind::Yaw, ws.yaw_inertia),
            (DofKind::AxleTorsion, 0.5 * ws.wheel_polar_inertia),
        ],
    );
    m.spring(
        "lateral_restraint",
        coord(&[("wheelset.lateral", 1.0)]),
        lateral_stiffness,
    );
    m.spring(
        "yaw_restraint",
        coord(&[("wheelset.yaw", 1.0)]),
        yaw_stiffness,
    );
    let tors = axle_torsion(&mut m, "wheelset", ws);
    m.wheel_rail(
        "contact",
        coord(&[("wheelset.lateral", 1.0)]),
        coord(&[("wheelset.yaw", 1.0)]),
        Some(tors),
        0.0,
        &contact(ws, None),
    )?;
    Ok(m.model)
}
