//! Classic validation cases: Wickens' restrained wheelset, the rigid and the interconnected
//! two-axle truck, and the Cooperrider bogie.
//!
//! Wheelsets are numbered from the front; a wheelset at x = +b ahead of a truck centre has lateral
//! coordinate y_truck + b·ψ_truck (x forward, y right, ψ nose-right; `docs/conventions.md`).

use super::build::{coord, Builder, Contact};
use crate::error::Result;
use crate::model::{CreepCoefficients, DofKind, Model};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Wickens' elastically restrained wheelset: lateral and yaw springs to a frame moving at V.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RestrainedWheelsetParams {
    /// Wheelset mass m \[kg\].
    pub mass: f64,
    /// Wheelset yaw inertia I \[kg·m²\].
    pub yaw_inertia: f64,
    /// Lateral restraint k_y \[N/m\] (0: none).
    pub lateral_stiffness: f64,
    /// Yaw restraint k_ψ \[N·m/rad\] (0: none).
    pub yaw_stiffness: f64,
    /// Longitudinal creep coefficient per wheel \[N\].
    pub f11: f64,
    /// Lateral creep coefficient per wheel \[N\].
    pub f22: f64,
    /// Lateral/spin creep coefficient per wheel \[N·m\].
    pub f23: f64,
    /// Spin creep coefficient per wheel \[N·m²\].
    pub f33: f64,
    /// Effective conicity λ \[-\].
    pub conicity: f64,
    /// Rolling radius r₀ \[m\].
    pub rolling_radius: f64,
    /// Half contact spacing l \[m\].
    pub contact_half_spacing: f64,
    /// Lateral gravitational stiffness k_gy \[N/m\].
    pub gravitational_stiffness: f64,
    /// Gravitational yaw stiffness k_gψ \[N·m/rad\].
    pub gravitational_yaw_stiffness: f64,
}

impl Default for RestrainedWheelsetParams {
    fn default() -> Self {
        RestrainedWheelsetParams {
            mass: 1250.0,
            yaw_inertia: 700.0,
            lateral_stiffness: 1.0e6,
            yaw_stiffness: 1.0e6,
            f11: 1.0e7,
            f22: 1.0e7,
            f23: 0.0,
            f33: 0.0,
            conicity: 0.05,
            rolling_radius: 0.4572,
            contact_half_spacing: 0.7163,
            gravitational_stiffness: 0.0,
            gravitational_yaw_stiffness: 0.0,
        }
    }
}

/// Build Wickens' restrained wheelset (2 DOF).
///
/// # Errors
/// [`crate::CoreError::InvalidModel`] if the wheel/rail element cannot be formed.
pub fn restrained_wheelset(p: &RestrainedWheelsetParams) -> Result<Model> {
    let mut m = Builder::new(
        "restrained_wheelset",
        "Wickens' elastically restrained wheelset on tangent track",
    );
    m.body(
        "wheelset",
        &[(DofKind::Lateral, p.mass), (DofKind::Yaw, p.yaw_inertia)],
    );
    if p.lateral_stiffness != 0.0 {
        m.spring(
            "lateral_restraint",
            coord(&[("wheelset.lateral", 1.0)]),
            p.lateral_stiffness,
        );
    }
    if p.yaw_stiffness != 0.0 {
        m.spring(
            "yaw_restraint",
            coord(&[("wheelset.yaw", 1.0)]),
            p.yaw_stiffness,
        );
    }
    let c = Contact {
        creep: CreepCoefficients {
            f11: p.f11,
            f22: p.f22,
            f23: p.f23,
            f33: p.f33,
        },
        gravitational_stiffness: p.gravitational_stiffness,
        gravitational_yaw_stiffness: p.gravitational_yaw_stiffness,
        ..Contact::conical(
            p.f11,
            p.f22,
            p.conicity,
            p.rolling_radius,
            p.contact_half_spacing,
        )
    };
    m.wheel_rail(
        "contact",
        coord(&[("wheelset.lateral", 1.0)]),
        coord(&[("wheelset.yaw", 1.0)]),
        None,
        0.0,
        &c,
    )?;
    Ok(m.model)
}

/// A two-axle truck whose wheelsets are rigidly held in the frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RigidTruckParams {
    /// Mass of one wheelset \[kg\].
    pub wheelset_mass: f64,
    /// Yaw inertia of one wheelset \[kg·m²\].
    pub wheelset_yaw_inertia: f64,
    /// Frame mass \[kg\].
    pub frame_mass: f64,
    /// Frame yaw inertia \[kg·m²\].
    pub frame_yaw_inertia: f64,
    /// Half wheelbase b \[m\].
    pub half_wheelbase: f64,
    /// Longitudinal creep coefficient per wheel \[N\].
    pub f11: f64,
    /// Lateral creep coefficient per wheel \[N\].
    pub f22: f64,
    /// Effective conicity λ \[-\].
    pub conicity: f64,
    /// Rolling radius r₀ \[m\].
    pub rolling_radius: f64,
    /// Half contact spacing l \[m\].
    pub contact_half_spacing: f64,
}

impl Default for RigidTruckParams {
    fn default() -> Self {
        RigidTruckParams {
            wheelset_mass: 1250.0,
            wheelset_yaw_inertia: 700.0,
            frame_mass: 2500.0,
            frame_yaw_inertia: 3000.0,
            half_wheelbase: 0.8636,
            f11: 1.0e7,
            f22: 1.0e7,
            conicity: 0.05,
            rolling_radius: 0.4572,
            contact_half_spacing: 0.7163,
        }
    }
}

/// Build the rigid truck (lateral and yaw of the truck): at high creep stiffness it hunts at
/// Klingel's frequency with the wheelbase factor, ω = V·√(λ/(r₀·l·(1 + b²/l²))).
///
/// # Errors
/// [`crate::CoreError::InvalidModel`] if a wheel/rail element cannot be formed.
pub fn rigid_truck(p: &RigidTruckParams) -> Result<Model> {
    let b = p.half_wheelbase;
    let mut m = Builder::new(
        "rigid_truck",
        "Two-axle truck with rigidly held wheelsets, free in lateral and yaw",
    );
    m.body(
        "truck",
        &[
            (DofKind::Lateral, 2.0 * p.wheelset_mass + p.frame_mass),
            (
                DofKind::Yaw,
                2.0 * (p.wheelset_yaw_inertia + p.wheelset_mass * b * b) + p.frame_yaw_inertia,
            ),
        ],
    );
    let c = Contact::conical(
        p.f11,
        p.f22,
        p.conicity,
        p.rolling_radius,
        p.contact_half_spacing,
    );
    for (name, x) in [("leading", b), ("trailing", -b)] {
        m.wheel_rail(
            &format!("{name}_contact"),
            coord(&[("truck.lateral", 1.0), ("truck.yaw", x)]),
            coord(&[("truck.yaw", 1.0)]),
            None,
            x,
            &c,
        )?;
    }
    Ok(m.model)
}

/// A generic two-axle truck with directly interconnected wheelsets (report Figure 3-3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InterconnectedTruckParams {
    /// Shear stiffness k_s \[N/m\] on d_s = y₁ − y₂ − b·(ψ₁ + ψ₂).
    pub shear_stiffness: f64,
    /// Bending stiffness k_b \[N·m/rad\] on d_b = ψ₁ − ψ₂.
    pub bending_stiffness: f64,
    /// Mass of one wheelset \[kg\].
    pub wheelset_mass: f64,
    /// Yaw inertia of one wheelset \[kg·m²\].
    pub wheelset_yaw_inertia: f64,
    /// Half wheelbase b \[m\].
    pub half_wheelbase: f64,
    /// Longitudinal creep coefficient per wheel \[N\].
    pub f11: f64,
    /// Lateral creep coefficient per wheel \[N\].
    pub f22: f64,
    /// Effective conicity λ \[-\].
    pub conicity: f64,
    /// Rolling radius r₀ \[m\].
    pub rolling_radius: f64,
    /// Half contact spacing l \[m\].
    pub contact_half_spacing: f64,
}

impl Default for InterconnectedTruckParams {
    fn default() -> Self {
        InterconnectedTruckParams {
            shear_stiffness: 1.0e7,
            bending_stiffness: 1.0e6,
            wheelset_mass: 1250.0,
            wheelset_yaw_inertia: 700.0,
            half_wheelbase: 0.8636,
            f11: 1.0e7,
            f22: 1.0e7,
            conicity: 0.05,
            rolling_radius: 0.4572,
            contact_half_spacing: 0.7163,
        }
    }
}

/// Build the interconnected truck: two wheelsets (lateral, yaw) joined by a shear and a bending
/// spring, both zero for rigid-truck motion; no frame mass and no restraint to the car body.
///
/// # Errors
/// [`crate::CoreError::InvalidModel`] if a wheel/rail element cannot be formed.
pub fn interconnected_truck(p: &InterconnectedTruckParams) -> Result<Model> {
    let b = p.half_wheelbase;
    let mut m = Builder::new(
        "interconnected_truck",
        "Two wheelsets with shear and bending interconnection stiffness",
    );
    let c = Contact::conical(
        p.f11,
        p.f22,
        p.conicity,
        p.rolling_radius,
        p.contact_half_spacing,
    );
    for (name, x) in [("leading", b), ("trailing", -b)] {
        let w = format!("{name}_wheelset");
        m.body(
            &w,
            &[
                (DofKind::Lateral, p.wheelset_mass),
                (DofKind::Yaw, p.wheelset_yaw_inertia),
            ],
        );
        m.wheel_rail(
            &format!("{name}_contact"),
            coord(&[(&format!("{w}.lateral"), 1.0)]),
            coord(&[(&format!("{w}.yaw"), 1.0)]),
            None,
            x,
            &c,
        )?;
    }
    m.spring(
        "shear",
        coord(&[
            ("leading_wheelset.lateral", 1.0),
            ("trailing_wheelset.lateral", -1.0),
            ("leading_wheelset.yaw", -b),
            ("trailing_wheelset.yaw", -b),
        ]),
        p.shear_stiffness,
    );
    m.spring(
        "bending",
        coord(&[
            ("leading_wheelset.yaw", 1.0),
            ("trailing_wheelset.yaw", -1.0),
        ]),
        p.bending_stiffness,
    );
    Ok(m.model)
}

/// The Cooperrider bogie's options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CooperriderParams {
    /// Include the flange contact as a dead-band spring (δ = 9.1 mm, k₀ = 14.6 MN/m); it adds
    /// nothing to a linear analysis at amplitudes inside the dead band.
    pub flange: bool,
    /// Saturate the creep forces by Vermeulen and Johnson's law, as the literature's bogie does
    /// (μ = 0.15, N = 66.82 kN per wheel: `refdata/cooperrider/params.toml`, μ recalled, N inferred
    /// from Hertz with the tabulated semi-axes); linear Kalker creep without it.
    pub creep_saturation: bool,
}

impl Default for CooperriderParams {
    fn default() -> Self {
        CooperriderParams {
            flange: true,
            creep_saturation: false,
        }
    }
}

/// The Cooperrider bogie (7 DOF), a literature validation case.
///
/// N. K. Cooperrider, "The hunting behavior of conventional railway trucks", ASME J. Eng. Ind. 94
/// (1972) 752–762, in the form used by H. Kaas-Petersen, "Chaos in a railway bogie", Acta
/// Mechanica 61 (1986) 89–107: lateral and yaw of each wheelset, lateral, yaw and roll of the
/// frame; conical wheels; the car body moves straight at V. Parameter values as collected in the
/// team's reference notes (`refdata/cooperrider/params.toml`, with their provenance there):
/// masses, inertias, stiffnesses, dampers and lengths as read in the DTU code DYTSI; G, a_e, b_e as
/// quoted from Kaas-Petersen by B. Hassard; r₀, λ, l, μ and the flange values recalled from the
/// literature; the creep factors φ = π/C11, ψ = π/C22 assumed from Kalker's table (ν = 0.25,
/// b/a = 0.598). Creep coefficients f11 = π·G·a_e·b_e/φ, f22 = π·G·a_e·b_e/ψ.
///
/// # Errors
/// [`crate::CoreError::InvalidModel`] if a wheel/rail element cannot be formed.
pub fn cooperrider_bogie(p: &CooperriderParams) -> Result<Model> {
    // [m] half contact spacing, half wheelbase, primary and secondary semi-spacings, heights
    let (a, b, d1, d2, h1, h2) = (0.7163, 1.074, 0.620, 0.680, 0.0762, 0.6584);
    let (r0, lam) = (0.4572, 0.05); // [m], [-]
    let (mw, iw, mf, i_f, ifx) = (1022.0, 678.0, 2918.9, 6780.0, 6780.0); // [kg], [kg m²]
    let (k1, k2, k3, k4, k5) = (1.823e6, 3.646e6, 3.646e6, 1.823e5, 3.333e5); // [N/m]
    let (damp1, damp2) = (2.0e4, 2.92e4); // [N s/m] secondary vertical and lateral dampers, per side
    let (g, ae, be, phi, psi) = (8.08e10, 6.578e-3, 3.934e-3, 0.6566, 0.6972); // [Pa], [m], [m], [-]
    let f11 = PI * g * ae * be / phi;
    let f22 = PI * g * ae * be / psi;
    let mut m = Builder::new(
        "cooperrider_bogie",
        "Cooperrider (1972) two-axle bogie, Kaas-Petersen (1986) form",
    );
    m.body(
        "frame",
        &[
            (DofKind::Lateral, mf),
            (DofKind::Yaw, i_f),
            (DofKind::Roll, ifx),
        ],
    );
    let mut c = Contact::conical(f11, f22, lam, r0, a);
    if p.creep_saturation {
        // [-], [N]: μ and the axle load 2·N (N = 66.82 kN per wheel)
        c.saturation = Some(0.15);
        c.axle_load = Some(2.0 * 6.682e4);
    }
    for (name, x) in [("leading", b), ("trailing", -b)] {
        let w = format!("{name}_wheelset");
        let (wl, wy) = (format!("{w}.lateral"), format!("{w}.yaw"));
        m.body(&w, &[(DofKind::Lateral, mw), (DofKind::Yaw, iw)]);
        m.wheel_rail(
            &format!("{w}.contact"),
            coord(&[(&wl, 1.0)]),
            coord(&[(&wy, 1.0)]),
            None,
            x,
            &c,
        )?;
        // Primary lateral springs (two axle boxes) at axle height, h1 below the frame's c.g.
        m.spring(
            &format!("{w}.primary_lateral"),
            coord(&[
                (&wl, 1.0),
                ("frame.lateral", -1.0),
                ("frame.yaw", -x),
                ("frame.roll", h1),
            ]),
            2.0 * k1,
        );
        // Primary longitudinal springs at ±d1: yaw stiffness 2·k2·d1².
        m.spring(
            &format!("{w}.primary_yaw"),
            coord(&[(&wy, 1.0), ("frame.yaw", -1.0)]),
            2.0 * k2 * d1 * d1,
        );
        if p.flange {
            m.clearance(&format!("{w}.flange"), coord(&[(&wl, 1.0)]), 9.1e-3, 1.46e7);
        }
    }
    // Primary vertical springs (four boxes at ±d1), secondary vertical springs and dampers (±d2).
    m.spring(
        "frame.roll_primary",
        coord(&[("frame.roll", 1.0)]),
        4.0 * k3 * d1 * d1,
    );
    m.spring(
        "frame.roll_secondary",
        coord(&[("frame.roll", 1.0)]),
        2.0 * k5 * d2 * d2,
    );
    m.damper(
        "frame.roll_damper",
        coord(&[("frame.roll", 1.0)]),
        2.0 * damp1 * d2 * d2,
    );
    // Secondary lateral spring and damper to the car body (moving straight), h2 above the c.g.
    m.spring(
        "frame.secondary_lateral",
        coord(&[("frame.lateral", 1.0), ("frame.roll", h2)]),
        2.0 * k4,
    );
    m.damper(
        "frame.secondary_damper",
        coord(&[("frame.lateral", 1.0), ("frame.roll", h2)]),
        2.0 * damp2,
    );
    Ok(m.model)
}
