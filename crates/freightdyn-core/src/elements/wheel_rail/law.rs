//! The nonlinear wheel/rail element: per-wheel rigid contact, normal forces, creepages with spin,
//! creep forces by the chosen law, and the generalised forces on the wheelset's (y, ψ, ϑ).
//!
//! # Kinematics (frames and signs of `docs/conventions.md`)
//!
//! Wheel w (R: s = +1, L: s = −1) sits at its displacement relative to its own rail
//! y_w = y − y_a − s·Δg/2 (alignment y_a, gauge widening Δg); its rolling radius r_w, contact
//! angle δ_w, lateral arm e_w and depth h_w below the axle come from the geometry, the wheelset
//! roll slope σ = dφ_w/dy at y − y_a. The axle turns at Ω_w = V/r₀ + s·ϑ̇/2 (the right wheel by
//! +ϑ/2). The wheel material's slip at the contact, divided by V, gives
//!
//! ```text
//!   ξ_w = 1 − Ω_w r_w/V − e_w ψ̇/V
//!   η_w = (ẏ − h_w σ (ẏ − ẏ_a) − V ψ) / (V cos δ_w)        (the slip normal to the contact
//!                                                           normal is zero: rigid contact)
//!   φ_w = (ψ̇ cos δ_w − s Ω_w sin δ_w) / V
//! ```
//!
//! # Forces
//!
//! The normal forces follow from the axle load W and the contact geometry by the statics of the
//! rigid frictionless wheelset (vertical balance, moment about the axle centre) when the geometry
//! gives per-wheel columns — their lateral components N_L sin δ_L − N_R sin δ_R are then the
//! gravitational force, exactly the geometry table's F_y/W times W; otherwise the gravitational
//! force is the element's −k_gy·y or the table's `lateral_force` column and each wheel carries
//! W/2. The creep forces (F_x, F_y, M_z) on each wheel in its contact frame give
//!
//! ```text
//!   Q_y = Σ_w F_y,w cos δ_w + F_grav + F_flange + W sin θ
//!   Q_ψ = Σ_w (−e_w F_x,w + M_z,w cos δ_w) − k_gψ ψ
//!   Q_ϑ = (r_L F_x,L − r_R F_x,R) / 2
//! ```
//!
//! with θ = cross-level/(2l) the track's cant (positive lowering the right rail). At the centred
//! position with δ₀ = 0 (the numbers, or tables without per-wheel columns) the Jacobian of this law
//! with linear creep is exactly [`super::wheel_rail_gains`]; per-wheel tables with a tread
//! angle δ₀ ≠ 0 differ from the classical linear element in terms of order δ₀² (cos δ₀ on the
//! lateral creepage and forces).

use super::creep::ResolvedCreepLaw;
use super::geometry::{geometry_gains, normal_forces, pose, Pose, TableRows, WheelContact};
use super::WheelRailParams;
use crate::analysis::linear::Excitation;
use crate::elements::ScalarLaw;
use crate::error::{CoreError, Result};
use crate::model::{ConstraintFunctions, EllipseSemiAxes, FlangeSpring, WheelRailContact};
use freightdyn_contact::creep::{
    linear_forces, CreepCoefficients, CreepForces, CreepMaterial, Creepage, KalkerTable,
};
use freightdyn_contact::hertz_semi_axes;

/// Contact angle above which a contact counts as a flange contact \[rad\] (30°; treads stay below
/// about 0.1 rad, flanges are at 60–75°).
pub const FLANGE_ANGLE: f64 = std::f64::consts::FRAC_PI_6;

/// The wheelset's state in the element's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetState {
    /// Lateral displacement y \[m\].
    pub y: f64,
    /// Yaw ψ \[rad\].
    pub yaw: f64,
    /// Relative wheel rotation ϑ \[rad\] (right wheel +ϑ/2; 0 without a torsion coordinate).
    pub torsion: f64,
    /// ẏ \[m/s\].
    pub lateral_rate: f64,
    /// ψ̇ \[rad/s\].
    pub yaw_rate: f64,
    /// ϑ̇ \[rad/s\].
    pub torsion_rate: f64,
}

impl WheelsetState {
    /// The six values \[y, ψ, ϑ, ẏ, ψ̇, ϑ̇\].
    pub fn from_array(v: [f64; 6]) -> Self {
        WheelsetState {
            y: v[0],
            yaw: v[1],
            torsion: v[2],
            lateral_rate: v[3],
            yaw_rate: v[4],
            torsion_rate: v[5],
        }
    }
}

/// Track irregularities at the wheelset (all zero by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackInputs {
    /// Alignment: lateral displacement of the track centre line y_a \[m\] (positive right).
    pub alignment: f64,
    /// Rate of the alignment seen by the moving wheelset ẏ_a = V·dy_a/dx \[m/s\].
    pub alignment_rate: f64,
    /// Cross-level: height of the left rail over the right one \[m\] (positive lowers the right).
    pub cross_level: f64,
    /// Gauge widening Δg \[m\] (each rail moves out by Δg/2).
    pub gauge: f64,
}

/// One contact's details.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactDetail {
    /// Lateral position of the contact in the track frame \[m\].
    pub lateral_position: f64,
    /// Rolling radius \[m\].
    pub rolling_radius: f64,
    /// Contact angle δ \[rad\].
    pub contact_angle: f64,
    /// Normal force \[N\] (NaN when no axle load is given).
    pub normal_force: f64,
    /// Creepages ξ \[-\], η \[-\], φ \[1/m\].
    pub creepage: Creepage,
    /// Creep forces on the wheel in the contact frame: F_x, F_y \[N\], M_z \[N·m\].
    pub forces: CreepForces,
    /// Ellipse semi-axes a (rolling direction), b \[m\] (NaN when unknown).
    pub semi_axes: [f64; 2],
    /// Flange contact: a dead-band flange spring in action on this wheel, a contact angle above
    /// [`FLANGE_ANGLE`], or a two-point row of the table.
    pub flange: bool,
    /// Lateral force of the rail on the wheel, track frame \[N\] (positive right).
    pub lateral_force: f64,
    /// Vertical force of the rail on the wheel, upwards \[N\] (NaN when no axle load is given).
    pub vertical_force: f64,
    /// L/V: lateral force towards the track centre over the vertical force \[-\].
    pub l_over_v: f64,
}

/// The element's output at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetForces {
    /// Generalised forces on (y, ψ, ϑ): \[N\], \[N·m\], \[N·m\].
    pub generalised: [f64; 3],
    /// Right wheel.
    pub right: ContactDetail,
    /// Left wheel.
    pub left: ContactDetail,
}

/// The resolved wheel/rail element.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelRailLaw {
    /// The linear element's parameters (creep scale applied).
    pub params: WheelRailParams,
    /// Tabulated constraint functions, if given (the element prepares its own copy of them for
    /// the evaluations in [`WheelRailLaw::new`]: build a new element for other tables).
    pub geometry: Option<Box<ConstraintFunctions>>,
    /// Creep law.
    pub creep_law: ResolvedCreepLaw,
    /// Friction coefficient μ \[-\] (0 when not given).
    pub friction: f64,
    /// Axle load W \[N\] (0 when not given).
    pub axle_load: f64,
    /// Combined material with the creep scale applied to its shear modulus.
    pub material: CreepMaterial,
    /// Effective (Hertz) modulus E* \[Pa\].
    pub effective_modulus: f64,
    /// Nominal ellipse at the static wheel load, if given.
    pub ellipse: Option<EllipseSemiAxes>,
    /// Creep coefficients from Kalker at each wheel's ellipse.
    pub creep_at_ellipse: bool,
    /// Dead-band flange spring.
    pub flange: Option<FlangeSpring>,
    /// Scale on the creep coefficients \[-\].
    pub creep_scale: f64,
    /// Kalker's Table E.3 read at the material's Poisson's ratio, once.
    kalker: KalkerTable,
    /// The geometry table prepared for the evaluations (segments with their rows' values and
    /// increments, 1/width, the roll slope, the sines and cosines of the contact angles), once.
    table: Option<Box<TableRows>>,
    /// Whether the creep forces need each wheel's ellipse or coefficients at it (the laws of
    /// the ellipse, `creep_at_ellipse`).
    wheel_ellipse: bool,
}

/// The wheels' vertical forces and L/V with the generalised forces: what a simulation's
/// derailment checks read at every step end ([`WheelRailLaw::wheel_loads`]), without the rest of
/// the contact details. The same numbers as [`WheelRailLaw::forces`] gives, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelLoads {
    /// Generalised forces on (y, ψ, ϑ): \[N\], \[N·m\], \[N·m\].
    pub generalised: [f64; 3],
    /// Vertical force of the rail on the right and the left wheel, upwards \[N\] (NaN when no
    /// axle load is given).
    pub vertical_force: [f64; 2],
    /// L/V of the right and the left wheel: lateral force towards the track centre over the
    /// vertical force \[-\].
    pub l_over_v: [f64; 2],
}

/// Where the evaluation of the force law puts each wheel's outputs: nowhere (the right-hand
/// side of a simulation needs only the generalised forces), the vertical force and L/V
/// ([`WheelLoads`]), or every [`ContactDetail`] ([`WheelsetForces`]). The same code computes the
/// forces and the outputs either way; the arithmetic of outputs not wanted is compiled out.
trait Details {
    /// Every field of [`ContactDetail`].
    const FULL: bool;
    /// The lateral and vertical forces and L/V (implied by `FULL`).
    const LOADS: bool;
    fn put(&mut self, wheel: usize, detail: ContactDetail);
    fn put_loads(&mut self, wheel: usize, vertical: f64, l_over_v: f64);
}

impl Details for () {
    const FULL: bool = false;
    const LOADS: bool = false;
    #[inline(always)]
    fn put(&mut self, _wheel: usize, _detail: ContactDetail) {}
    #[inline(always)]
    fn put_loads(&mut self, _wheel: usize, _vertical: f64, _l_over_v: f64) {}
}

impl Details for WheelsetForces {
    const FULL: bool = true;
    const LOADS: bool = true;
    #[inline(always)]
    fn put(&mut self, wheel: usize, detail: ContactDetail) {
        if wheel == 0 {
            self.right = detail;
        } else {
            self.left = detail;
        }
    }
    #[inline(always)]
    fn put_loads(&mut self, _wheel: usize, _vertical: f64, _l_over_v: f64) {}
}

impl Details for WheelLoads {
    const FULL: bool = false;
    const LOADS: bool = true;
    #[inline(always)]
    fn put(&mut self, _wheel: usize, _detail: ContactDetail) {}
    #[inline(always)]
    fn put_loads(&mut self, wheel: usize, vertical: f64, l_over_v: f64) {
        self.vertical_force[wheel] = vertical;
        self.l_over_v[wheel] = l_over_v;
    }
}

/// The vertical forces and L/V written into a [`WheelsetForces`] (its `right` and `left`
/// `vertical_force` and `l_over_v`; the other details left as they were): the
/// [`WheelLoads`] outputs where a caller keeps one buffer for both kinds of request
/// ([`WheelRailLaw::wheel_loads_into`]).
struct LoadsInto<'a>(&'a mut WheelsetForces);

impl Details for LoadsInto<'_> {
    const FULL: bool = false;
    const LOADS: bool = true;
    #[inline(always)]
    fn put(&mut self, _wheel: usize, _detail: ContactDetail) {}
    #[inline(always)]
    fn put_loads(&mut self, wheel: usize, vertical: f64, l_over_v: f64) {
        let d = if wheel == 0 {
            &mut self.0.right
        } else {
            &mut self.0.left
        };
        d.vertical_force = vertical;
        d.l_over_v = l_over_v;
    }
}

/// A forward speed prepared for one element's force law ([`WheelRailLaw::rolling_speed`]): V
/// \[m/s\] checked finite and > 0, 1/V \[s/m\] and the axle's spin Ω = V/r₀ \[rad/s\] at the
/// element's nominal rolling radius r₀. A simulator makes it once per evaluation for all the
/// elements of one radius (the `*_at` entry points) instead of once per element call; the
/// forces are bit for bit those of the calls taking V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingSpeed {
    speed: f64,
    inv_speed: f64,
    spin: f64,
}

impl RollingSpeed {
    /// Forward speed V \[m/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The axle's spin Ω \[rad/s\].
    pub fn spin(&self) -> f64 {
        self.spin
    }
}

/// What both wheels of one evaluation share: the state, forward speed V \[m/s\] and 1/V
/// \[s/m\], the axle's spin Ω \[rad/s\], the roll rate σ·(ẏ − ẏ_a) \[rad/s\], each wheel's
/// lateral force of the normal loads and of the flange spring \[N\].
struct Kinematics<'a> {
    state: &'a WheelsetState,
    speed: f64,
    inv_speed: f64,
    spin: f64,
    roll_rate: f64,
    grav_lateral: [f64; 2],
    flange_force: [f64; 2],
}

/// A speed that is not finite and > 0.
#[cold]
fn bad_speed(speed: f64) -> CoreError {
    bad("speed", speed, "must be finite and > 0 [m/s]")
}

fn invalid(msg: String) -> CoreError {
    CoreError::InvalidModel(msg)
}

fn bad(name: &'static str, value: f64, reason: &'static str) -> CoreError {
    CoreError::InvalidInput {
        name,
        value,
        reason,
    }
}

impl WheelRailLaw {
    /// Resolve the element from its checked linear parameters, its geometry and its contact data
    /// (`ctx` names the element in errors).
    ///
    /// # Errors
    /// `InvalidModel` for inconsistent contact data (a saturating law without μ or axle load, a
    /// law that needs the ellipse without curvatures or `ellipse`, spin coefficients with the
    /// Vermeulen–Johnson law, bad numbers).
    pub fn new(
        params: WheelRailParams,
        geometry: Option<Box<ConstraintFunctions>>,
        contact: Option<&WheelRailContact>,
        creep_scale: f64,
        ctx: &str,
    ) -> Result<Self> {
        let default = WheelRailContact::default();
        let c = contact.unwrap_or(&default);
        let pos = |what: &str, v: f64| -> Result<f64> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(invalid(format!(
                    "{ctx}: contact.{what} = {v} must be finite and > 0"
                )))
            }
        };
        let friction = c
            .friction_coefficient
            .map(|m| pos("friction_coefficient", m))
            .transpose()?;
        let axle_load = c.axle_load.map(|w| pos("axle_load", w)).transpose()?;
        let m = c.material.unwrap_or_default();
        let e = pos("material.young_modulus", m.young_modulus)?;
        let nu = m.poisson_ratio;
        if !(0.0..=0.5).contains(&nu) {
            return Err(invalid(format!(
                "{ctx}: contact.material.poisson_ratio = {nu} must lie in [0, 0.5]"
            )));
        }
        let g = e / (2.0 * (1.0 + nu));
        let material = CreepMaterial {
            shear_modulus: g * creep_scale,
            poisson_ratio: nu,
            difference_parameter: 0.0,
        };
        if let Some(el) = &c.ellipse {
            pos("ellipse.a", el.a)?;
            pos("ellipse.b", el.b)?;
        }
        if let Some(f) = &c.flange {
            for (what, v) in [
                ("flange.clearance", f.clearance),
                ("flange.stiffness", f.stiffness),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(invalid(format!("{ctx}: contact.{what} = {v} must be >= 0")));
                }
            }
        }
        let creep_law = ResolvedCreepLaw::new(&c.creep_law, nu)
            .map_err(|err| invalid(format!("{ctx}: contact.creep_law: {err}")))?;
        let curvatures = geometry
            .as_ref()
            .and_then(|g| g.right.as_ref())
            .is_some_and(|w| w.has_curvatures());
        let has_ellipse = c.ellipse.is_some() || (curvatures && axle_load.is_some());
        if creep_law.saturates() && (friction.is_none() || axle_load.is_none()) {
            return Err(invalid(format!(
                "{ctx}: the saturating creep laws need contact.friction_coefficient and \
                 contact.axle_load"
            )));
        }
        if (creep_law.needs_ellipse() || c.creep_at_ellipse) && !has_ellipse {
            return Err(invalid(format!(
                "{ctx}: this creep law (or creep_at_ellipse) needs the contact ellipse: \
                 contact.ellipse, or geometry curvature columns with contact.axle_load"
            )));
        }
        if creep_law == ResolvedCreepLaw::VermeulenJohnson
            && (params.creep.f23 != 0.0 || params.creep.f33 != 0.0)
        {
            return Err(invalid(format!(
                "{ctx}: the vermeulen_johnson law has no spin terms: set f23 = f33 = 0 or use \
                 shen_hedrick_elkins"
            )));
        }
        let wheel_ellipse = creep_law.needs_ellipse() || c.creep_at_ellipse;
        let table = geometry.as_deref().map(|g| Box::new(TableRows::new(g)));
        let law = WheelRailLaw {
            params,
            geometry,
            creep_law,
            friction: friction.unwrap_or(0.0),
            axle_load: axle_load.unwrap_or(0.0),
            material,
            effective_modulus: e / (2.0 * (1.0 - nu * nu)),
            ellipse: c.ellipse,
            creep_at_ellipse: c.creep_at_ellipse,
            flange: c.flange,
            creep_scale,
            kalker: KalkerTable::new(nu)
                .map_err(|err| invalid(format!("{ctx}: contact.material: {err}")))?,
            table,
            wheel_ellipse,
        };
        if law.creep_at_ellipse {
            law.centred_creep()
                .map_err(|err| invalid(format!("{ctx}: creep at the centred ellipse: {err}")))?;
        }
        Ok(law)
    }

    /// True when the linear gains need no operating amplitude (no tables, no flange spring).
    pub fn is_linear(&self) -> bool {
        self.geometry.is_none() && self.flange.is_none()
    }

    /// The linear element's parameters at amplitude (or RMS) `amplitude` \[m\] of the lateral
    /// motion: the geometry's describing functions ([`geometry_gains`]), the flange spring's
    /// (a dead band's, added to k_gy), and with `creep_at_ellipse` the centred wheels' mean Kalker
    /// coefficients. Without tables and flange spring these are the element's own numbers.
    ///
    /// # Errors
    /// Errors of the describing functions (an amplitude beyond the table).
    pub fn gains(&self, excitation: Excitation, amplitude: f64) -> Result<WheelRailParams> {
        let mut p = match &self.geometry {
            Some(g) => geometry_gains(g, excitation, amplitude)?.apply(&self.params),
            None => self.params,
        };
        if let Some(f) = &self.flange {
            let (k, _) = ScalarLaw::Clearance(f.clearance, f.stiffness)
                .equivalent_gains(excitation, amplitude, 1.0)?;
            p.gravitational_stiffness += k;
        }
        if self.creep_at_ellipse {
            p.creep = self.centred_creep()?;
        }
        Ok(p)
    }

    /// Mean creep coefficients of the two wheels at the centred position.
    fn centred_creep(&self) -> Result<crate::model::CreepCoefficients> {
        let pose = self.pose(0.0, 0.0, 0.0)?;
        let (nr, nl) = self.loads(&pose.wheels);
        let fr = self.coefficients(&pose.wheels[0], nr)?.0;
        let fl = self.coefficients(&pose.wheels[1], nl)?.0;
        Ok(crate::model::CreepCoefficients {
            f11: 0.5 * (fr.f11 + fl.f11),
            f22: 0.5 * (fr.f22 + fl.f22),
            f23: 0.5 * (fr.f23 + fl.f23),
            f33: 0.5 * (fr.f33 + fl.f33),
        })
    }

    /// Normal forces (N_R, N_L) \[N\]: statics with per-wheel columns, else W/2 each; NaN without
    /// an axle load.
    fn loads(&self, wheels: &[WheelContact; 2]) -> (f64, f64) {
        if self.axle_load <= 0.0 {
            return (f64::NAN, f64::NAN);
        }
        if self.table.as_ref().is_some_and(|t| t.per_wheel()) {
            normal_forces(self.axle_load, &wheels[0], &wheels[1])
        } else {
            (0.5 * self.axle_load, 0.5 * self.axle_load)
        }
    }

    /// One wheel's ellipse semi-axes (NaN when unknown) at normal force `n` \[N\]: the Hertz
    /// ellipse of the wheel's relative curvatures at its own normal force (its shape from the
    /// curvature ratio alone, its size ∝ n^{1/3}: [`hertz_semi_axes`], equal to the full Hertz
    /// solve to ~1e-15), else the given nominal ellipse scaled by (2n/W)^{1/3}.
    #[inline]
    fn semi_axes(&self, w: &WheelContact, n: f64) -> Result<[f64; 2]> {
        Ok(if w.curvature[0].is_finite() && n > 0.0 {
            hertz_semi_axes(w.curvature[0], w.curvature[1], self.effective_modulus, n)?
        } else if let Some(el) = &self.ellipse {
            let k = if n > 0.0 && self.axle_load > 0.0 {
                (2.0 * n / self.axle_load).cbrt()
            } else {
                1.0
            };
            [el.a * k, el.b * k]
        } else {
            [f64::NAN; 2]
        })
    }

    /// One wheel's creep coefficients and ellipse semi-axes (NaN when unknown) at normal force
    /// `n` \[N\]: [`Self::semi_axes`] and Kalker's coefficients at its a/b from the table read at
    /// the element's ν when it was built (bit for bit `kalker_coefficients`) with
    /// `creep_at_ellipse`, else the given coefficients.
    fn coefficients(&self, w: &WheelContact, n: f64) -> Result<(CreepCoefficients, [f64; 2])> {
        let ab = self.semi_axes(w, n)?;
        let f = if self.creep_at_ellipse && ab[0].is_finite() {
            let k = self.kalker.coefficients(ab[0] / ab[1])?;
            let (g, s) = (self.material.shear_modulus, ab[0] * ab[1]);
            CreepCoefficients {
                f11: g * s * k.c11,
                f22: g * s * k.c22,
                f23: g * s * s.sqrt() * k.c23,
                f33: g * s * s * k.c33,
                kalker: k,
            }
        } else {
            given_coefficients(&self.params)
        };
        Ok((f, ab))
    }

    /// The geometry at the wheel displacements relative to their rails `y_right`, `y_left` and
    /// the wheelset's relative to the track centre `y_mid` \[m\].
    #[inline(always)]
    pub(crate) fn pose(&self, y_right: f64, y_left: f64, y_mid: f64) -> Result<Pose> {
        let at = match self.table.as_deref() {
            Some(t) => Some((t, t.locate(y_right, y_left, y_mid)?)),
            None => None,
        };
        Ok(pose(
            &self.params,
            at.as_ref().map(|(t, a)| (*t, a)),
            self.axle_load > 0.0,
            y_right,
            y_left,
            y_mid,
        ))
    }

    /// Forces at `state`, forward speed `speed` \[m/s\] and track inputs `inputs`, written into
    /// `out` with each wheel's details. Allocation-free.
    ///
    /// # Errors
    /// `InvalidInput` for a non-finite state or input, a speed that is not finite and > 0, or a
    /// displacement beyond the geometry table; the contact crate's errors of Hertz or the creep
    /// laws.
    pub fn forces(
        &self,
        state: &WheelsetState,
        speed: f64,
        inputs: &TrackInputs,
        out: &mut WheelsetForces,
    ) -> Result<()> {
        let rs = self.rolling_speed(speed)?;
        self.forces_at(state, &rs, inputs, out)
    }

    /// Forward speed `speed` \[m/s\] prepared for this element's `*_at` calls: 1/V and the
    /// spin V/r₀ at its nominal rolling radius r₀, made once (the same for every element of the
    /// same r₀).
    ///
    /// # Errors
    /// `InvalidInput` for a speed that is not finite and > 0.
    #[inline]
    pub fn rolling_speed(&self, speed: f64) -> Result<RollingSpeed> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(bad_speed(speed));
        }
        Ok(RollingSpeed {
            speed,
            inv_speed: 1.0 / speed,
            spin: speed / self.params.rolling_radius,
        })
    }

    /// Whether `other`'s [`Self::rolling_speed`] is this element's at every speed (the same
    /// nominal rolling radius, bit for bit).
    pub fn same_rolling_speed(&self, other: &WheelRailLaw) -> bool {
        self.params.rolling_radius.to_bits() == other.params.rolling_radius.to_bits()
    }

    /// [`Self::forces`] at the prepared speed `speed` ([`Self::rolling_speed`]).
    ///
    /// # Errors
    /// As [`Self::forces`] (the speed is checked when it is prepared).
    #[inline]
    pub fn forces_at(
        &self,
        state: &WheelsetState,
        speed: &RollingSpeed,
        inputs: &TrackInputs,
        out: &mut WheelsetForces,
    ) -> Result<()> {
        out.generalised = self.evaluate(state, speed, inputs, out)?;
        Ok(())
    }

    /// [`Self::forces`] with the axle's spin Ω \[rad/s\] given by the caller (a host that
    /// integrates the wheelset's rotation) instead of V/r₀: the wheels turn at Ω ± ϑ̇/2.
    /// [`Self::forces`] is this with Ω = V/r₀, bit for bit.
    ///
    /// # Errors
    /// As [`Self::forces`], and `InvalidInput` for a spin that is not finite and ≥ 0.
    pub fn forces_at_spin(
        &self,
        state: &WheelsetState,
        speed: f64,
        spin: f64,
        inputs: &TrackInputs,
        out: &mut WheelsetForces,
    ) -> Result<()> {
        // A bad speed is reported first (by `evaluate`), then a bad spin.
        if !(speed.is_finite() && speed > 0.0) {
            return Err(bad_speed(speed));
        }
        if !(spin.is_finite() && spin >= 0.0) {
            return Err(bad("spin", spin, "must be finite and >= 0 [rad/s]"));
        }
        let rs = RollingSpeed {
            speed,
            inv_speed: 1.0 / speed,
            spin,
        };
        self.forces_at(state, &rs, inputs, out)
    }

    /// The generalised forces on (y, ψ, ϑ) alone (\[N\], \[N·m\], \[N·m\]): the same evaluation
    /// as [`WheelRailLaw::forces`] (bit for bit the same numbers) without filling the wheels'
    /// details, for a simulation's right-hand side.
    ///
    /// # Errors
    /// As [`WheelRailLaw::forces`].
    #[inline]
    pub fn generalised_forces(
        &self,
        state: &WheelsetState,
        speed: f64,
        inputs: &TrackInputs,
    ) -> Result<[f64; 3]> {
        let rs = self.rolling_speed(speed)?;
        self.generalised_forces_at(state, &rs, inputs)
    }

    /// [`Self::generalised_forces`] at the prepared speed `speed` ([`Self::rolling_speed`]).
    ///
    /// # Errors
    /// As [`Self::forces`] (the speed is checked when it is prepared).
    #[inline]
    pub fn generalised_forces_at(
        &self,
        state: &WheelsetState,
        speed: &RollingSpeed,
        inputs: &TrackInputs,
    ) -> Result<[f64; 3]> {
        self.evaluate(state, speed, inputs, &mut ())
    }

    /// A non-finite value of `state` or `inputs` as an `InvalidInput` error naming it.
    #[cold]
    fn check_finite(state: &WheelsetState, inputs: &TrackInputs) -> Result<()> {
        for (name, v) in [
            ("y", state.y),
            ("yaw", state.yaw),
            ("torsion", state.torsion),
            ("lateral_rate", state.lateral_rate),
            ("yaw_rate", state.yaw_rate),
            ("torsion_rate", state.torsion_rate),
            ("alignment", inputs.alignment),
            ("alignment_rate", inputs.alignment_rate),
            ("cross_level", inputs.cross_level),
            ("gauge", inputs.gauge),
        ] {
            if !v.is_finite() {
                return Err(bad(
                    name,
                    v,
                    "must be finite (state [m], [rad] and their rates)",
                ));
            }
        }
        Ok(())
    }

    /// The wheels' vertical forces and L/V with the generalised forces at `state`, forward speed
    /// `speed` \[m/s\] and track inputs `inputs`, into `out`: the derailment checks' outputs,
    /// the same evaluation as [`WheelRailLaw::forces`] (bit for bit the same numbers) without
    /// the other contact details.
    ///
    /// # Errors
    /// As [`WheelRailLaw::forces`].
    #[inline]
    pub fn wheel_loads(
        &self,
        state: &WheelsetState,
        speed: f64,
        inputs: &TrackInputs,
        out: &mut WheelLoads,
    ) -> Result<()> {
        let rs = self.rolling_speed(speed)?;
        out.generalised = self.evaluate(state, &rs, inputs, out)?;
        Ok(())
    }

    /// [`Self::wheel_loads`] at the prepared speed `speed` ([`Self::rolling_speed`]) into a
    /// [`WheelsetForces`]: its generalised forces and each wheel's `vertical_force` and
    /// `l_over_v` are set (bit for bit those [`Self::forces_at`] gives), its other details left
    /// as they were.
    ///
    /// # Errors
    /// As [`Self::forces`] (the speed is checked when it is prepared).
    #[inline]
    pub fn wheel_loads_into(
        &self,
        state: &WheelsetState,
        speed: &RollingSpeed,
        inputs: &TrackInputs,
        out: &mut WheelsetForces,
    ) -> Result<()> {
        out.generalised = self.evaluate(state, speed, inputs, &mut LoadsInto(out))?;
        Ok(())
    }

    /// The force law at the prepared forward speed and axle spin `speed`: the generalised
    /// forces, each wheel's outputs into `details`. The creep law is chosen here,
    /// once per call: the linear and Vermeulen–Johnson laws are evaluated inline (they cannot
    /// fail), the others through [`ResolvedCreepLaw::forces`].
    #[inline(always)]
    fn evaluate<D: Details>(
        &self,
        state: &WheelsetState,
        speed: &RollingSpeed,
        inputs: &TrackInputs,
        details: &mut D,
    ) -> Result<[f64; 3]> {
        match &self.creep_law {
            ResolvedCreepLaw::Linear => {
                self.evaluate_with(state, speed, inputs, details, |f, _, _, c| {
                    Ok(linear_forces(f, c))
                })
            }
            ResolvedCreepLaw::VermeulenJohnson => {
                let mu = self.friction;
                self.evaluate_with(state, speed, inputs, details, |f, _, n, c| {
                    Ok(super::creep::vermeulen_johnson(f, c, n, mu))
                })
            }
            law => self.evaluate_with(state, speed, inputs, details, |f, ab, n, c| {
                law.forces(f, ab, n, self.friction, &self.material, c)
            }),
        }
    }

    /// [`Self::evaluate`] with the creep law `creep` (coefficients, semi-axes \[m\], normal
    /// force \[N\], creepages → the wheel's creep forces).
    #[inline(always)]
    fn evaluate_with<D: Details>(
        &self,
        state: &WheelsetState,
        speed: &RollingSpeed,
        inputs: &TrackInputs,
        details: &mut D,
        creep: impl Fn(&CreepCoefficients, [f64; 2], f64, &Creepage) -> Result<CreepForces>,
    ) -> Result<[f64; 3]> {
        // One test of the sum (non-finite if any value is; finite values that overflow it are
        // looked at one by one and pass).
        let sum = state.y
            + state.yaw
            + state.torsion
            + state.lateral_rate
            + state.yaw_rate
            + state.torsion_rate
            + inputs.alignment
            + inputs.alignment_rate
            + inputs.cross_level
            + inputs.gauge;
        if !sum.is_finite() {
            Self::check_finite(state, inputs)?;
        }
        let p = &self.params;
        let v = speed.speed;
        let y_mid = state.y - inputs.alignment;
        let half_gauge = 0.5 * inputs.gauge;
        let (y_right, y_left) = (y_mid - half_gauge, y_mid + half_gauge);
        // The positions located first (the only error of the geometry), then the geometry.
        let at = match self.table.as_deref() {
            Some(t) => Some((t, t.locate(y_right, y_left, y_mid)?)),
            None => None,
        };
        let pose = pose(
            &self.params,
            at.as_ref().map(|(t, a)| (*t, a)),
            self.axle_load > 0.0,
            y_right,
            y_left,
            y_mid,
        );
        let (nr, nl) = self.loads(&pose.wheels);
        let roll_rate = pose.roll_slope * (state.lateral_rate - inputs.alignment_rate);
        let grav_lateral = if pose.lateral_force.is_nan() {
            // Lateral components of the statics' normal forces (towards the track centre).
            [
                -nr * pose.wheels[0].sin_cos.0,
                nl * pose.wheels[1].sin_cos.0,
            ]
        } else {
            [0.5 * pose.lateral_force; 2]
        };
        let mut flange_force = [0.0; 2];
        if let Some(f) = &self.flange {
            if y_mid.abs() > f.clearance {
                let force = -f.stiffness * (y_mid - f.clearance * y_mid.signum());
                flange_force[if y_mid > 0.0 { 0 } else { 1 }] = force;
            }
        }
        // 1/(V cos δ) of each wheel, one division when both wheels' angles have the same cosine
        // (always for tables without per-wheel columns and no gauge input).
        let (cr, cl) = (pose.wheels[0].sin_cos.1, pose.wheels[1].sin_cos.1);
        let inv_right = 1.0 / (v * cr);
        let inv_left = if cl.to_bits() == cr.to_bits() {
            inv_right
        } else {
            1.0 / (v * cl)
        };
        let mut q = [0.0; 3];
        let k = Kinematics {
            state,
            speed: v,
            inv_speed: speed.inv_speed,
            spin: speed.spin,
            roll_rate,
            grav_lateral,
            flange_force,
        };
        let [right, left] = pose.wheels;
        self.wheel(&k, 0, right, nr, inv_right, &creep, details, &mut q)?;
        self.wheel(&k, 1, left, nl, inv_left, &creep, details, &mut q)?;
        // The cant θ = c/(2l) only with a cross-level (no division otherwise).
        q[0] += grav_lateral[0]
            + grav_lateral[1]
            + flange_force[0]
            + flange_force[1]
            + if inputs.cross_level == 0.0 {
                0.0
            } else {
                self.axle_load * (inputs.cross_level / (2.0 * p.contact_half_spacing)).sin()
            };
        q[1] -= p.gravitational_yaw_stiffness * state.yaw;
        Ok(q)
    }

    /// Wheel `i` (0 right, 1 left) of the evaluation `k`: its contact `w`, normal force `n`
    /// \[N\], 1/(V cos δ) `inv_vc` \[s/m\]; its creepages and creep forces (law `creep`), its
    /// share of the generalised forces added to `q`, its outputs into `details`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn wheel<D: Details>(
        &self,
        k: &Kinematics<'_>,
        i: usize,
        w: WheelContact,
        n: f64,
        inv_vc: f64,
        creep: &impl Fn(&CreepCoefficients, [f64; 2], f64, &Creepage) -> Result<CreepForces>,
        details: &mut D,
        q: &mut [f64; 3],
    ) -> Result<()> {
        let state = k.state;
        let s = if i == 0 { 1.0 } else { -1.0 };
        let (sd, cd) = w.sin_cos;
        let omega = k.spin + s * 0.5 * state.torsion_rate;
        let creepage = Creepage {
            longitudinal: 1.0
                - omega * w.rolling_radius * k.inv_speed
                - w.lateral_arm * state.yaw_rate * k.inv_speed,
            lateral: (state.lateral_rate - w.vertical_arm * k.roll_rate - k.speed * state.yaw)
                * inv_vc,
            spin: (state.yaw_rate * cd - s * omega * sd) * k.inv_speed,
        };
        let lost = n <= 0.0;
        // The wheel's own ellipse and coefficients only where the forces need them, its
        // semi-axes also where the details do (otherwise the given coefficients).
        let (f, ab) = if self.wheel_ellipse {
            self.coefficients(&w, n)?
        } else if D::FULL {
            (given_coefficients(&self.params), self.semi_axes(&w, n)?)
        } else {
            (given_coefficients(&self.params), [f64::NAN; 2])
        };
        let forces = if lost {
            CreepForces::default()
        } else {
            creep(&f, ab, n, &creepage)?
        };
        q[0] += forces.fy * cd;
        q[1] += -w.lateral_arm * forces.fx + forces.mz * cd;
        q[2] += -0.5 * s * w.rolling_radius * forces.fx;
        if D::LOADS {
            let lateral = k.grav_lateral[i] + forces.fy * cd + k.flange_force[i];
            let vertical = if n.is_nan() {
                f64::NAN
            } else {
                n.max(0.0) * cd + s * forces.fy * sd
            };
            let l_over_v = -s * lateral / vertical;
            details.put_loads(i, vertical, l_over_v);
            if D::FULL {
                details.put(
                    i,
                    ContactDetail {
                        lateral_position: state.y + w.lateral_arm,
                        rolling_radius: w.rolling_radius,
                        contact_angle: w.contact_angle,
                        normal_force: if lost { n.max(0.0) } else { n },
                        creepage,
                        forces,
                        semi_axes: ab,
                        flange: k.flange_force[i] != 0.0
                            || w.contact_angle > FLANGE_ANGLE
                            || w.two_point,
                        lateral_force: lateral,
                        vertical_force: vertical,
                        l_over_v,
                    },
                );
            }
        }
        Ok(())
    }
}

/// The element's creep coefficients `p.creep` as the creep laws take them (Kalker's c_ij
/// unknown).
#[inline(always)]
fn given_coefficients(p: &WheelRailParams) -> CreepCoefficients {
    let given = p.creep;
    CreepCoefficients {
        f11: given.f11,
        f22: given.f22,
        f23: given.f23,
        f33: given.f33,
        kalker: freightdyn_contact::creep::KalkerCoefficients {
            c11: f64::NAN,
            c22: f64::NAN,
            c23: f64::NAN,
            c33: f64::NAN,
        },
    }
}

/// The hook of the creep describing function ([`super::creep_df`]): kept apart from the force
/// law's hot path.
impl WheelRailLaw {
    /// Each wheel's creep coefficients, ellipse semi-axes \[m\] (NaN when unknown) and normal force
    /// \[N\] at the centred position, right wheel first: what the force law gives the creep law
    /// there.
    ///
    /// # Errors
    /// Errors of the geometry at the centred position or of the Hertz ellipse.
    pub(super) fn centred_wheels(&self) -> Result<[(CreepCoefficients, [f64; 2], f64); 2]> {
        let pose = self.pose(0.0, 0.0, 0.0)?;
        let (nr, nl) = self.loads(&pose.wheels);
        let (fr, abr) = self.coefficients(&pose.wheels[0], nr)?;
        let (fl, abl) = self.coefficients(&pose.wheels[1], nl)?;
        Ok([(fr, abr, nr), (fl, abl, nl)])
    }
}
