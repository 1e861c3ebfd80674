//! Linearisation of a model about the centred equilibrium on tangent track at speed V.
//!
//! The equations of motion are M q̈ + C(V) q̇ + K(V) q = 0, with M constant. Each element adds
//! Jᵀ·G·J to K or C, where J is its coordinate row(s) and G its linear gain:
//!
//! * springs and dampers: their own k and c;
//! * nonlinear one-coordinate elements: their *equivalent linear gains* at an operating amplitude
//!   chosen by the user — for sinusoidal relative motion of amplitude X at frequency ω the
//!   describing function (first-harmonic balance), for Gaussian relative motion of RMS σ (and
//!   velocity RMS ω·σ) the statistical-linearisation gain; each element defines its own, beside its
//!   force law, in [`crate::elements::scalar`];
//! * the wheel/rail element: Kalker's linear creep forces of both wheels (per wheel
//!   F_x = −f11 ξ, F_y = −f22 η − f23 φ, M_z = f23 η − f33 φ) with the creepages
//!   ξ_R,L = ∓(λ·y/r₀ + l·ψ̇/V), η = (1 − r₀σ)·ẏ/V − ψ, φ_R,L = ψ̇/V ∓ δ_R,L/r₀ (frames and signs of
//!   `docs/conventions.md`), plus the gravitational stiffnesses. σ = dφ_w/dy is the slope of the
//!   wheelset roll constraint (the contact points move laterally by −r₀·φ̇_w as the wheelset rolls)
//!   and Δ' = d(δ_R − δ_L)/dy the slope of the contact-angle difference (the spin of the tilted
//!   contact normals: the two wheels' spins no longer cancel when the wheelset is displaced):
//!
//! ```text
//!   Q_y = −2 f22 ((1 − r₀σ) ẏ/V − ψ) − 2 f23 ψ̇/V + f23 Δ' y / r₀ − k_gy y
//!   Q_ψ = −2 f11 l (λ y / r₀ + l ψ̇ / V) + 2 f23 ((1 − r₀σ) ẏ/V − ψ) − 2 f33 ψ̇/V
//!         + f33 Δ' y / r₀ − k_gψ ψ
//! ```
//!
//! which is the classical linear wheelset (Wickens 1965; Garg & Dukkipati, *Dynamics of Railway
//! Vehicle Systems*, 1984, ch. 6) with the contact-angle spin term that partly cancels the
//! gravitational stiffness. With axle torsion (the wheels' relative rotation ϑ, right wheel +ϑ/2)
//! the longitudinal creepages gain ∓r₀ϑ̇/(2V): Q_ψ gains −f11·l·r₀·ϑ̇/V and
//! Q_ϑ = −f11·(λ·y + l·r₀·ψ̇/V + r₀²·ϑ̇/(2V)).
//!
//! With tabulated constraint functions the geometry numbers are their describing functions at
//! the element's operating amplitude A (sinusoidal) or RMS σ (Gaussian),
//! [`freightdyn_contact::geometry::quasilinear`]: λ = N_Δr/2, Δ' = N_(δR−δL), σ = N_φ and
//! k_gy = −N_(Q_y).
//!
//! A [`Linearizer`] given the sinusoidal motion of a wheel/rail element with a saturating creep
//! law ([`Linearizer::set_creep_motion`], as the quasi-linear analysis does) replaces its creep
//! forces by their describing function, a real 2×2 gain per wheel on the linear creep force
//! ([`crate::elements::wheel_rail::creep_df`]).
//!
//! Every creep damping term is proportional to 1/V and nothing else depends on V, so
//! [`CompiledModel::linearise`] evaluates the gains once and K(V) = K, C(V) = C₀ + C₁/V.
//!
//! The state is x = \[q, q̇\] and ẋ = A x with A = \[\[0, I\], \[−M⁻¹K, −M⁻¹C\]\].

use super::modal::C64;
use crate::elements::wheel_rail::{
    wheel_rail_gains, wheel_rail_gains_saturated, CreepGains, CreepMotion, WheelRailLaw,
    WheelRailParams,
};
use crate::error::{CoreError, Result};
use crate::model::compile::{CompiledModel, Resolved, Sparse};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The kind of relative motion a nonlinear element is linearised for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Excitation {
    /// Sinusoidal relative motion of amplitude X: describing functions.
    #[default]
    Sinusoidal,
    /// Gaussian relative motion of RMS σ: statistical linearisation.
    Gaussian,
}

/// Operating point of one element: its deflection amplitude (or RMS) and frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Operating {
    /// Deflection amplitude X (sinusoidal) or RMS σ (Gaussian) \[m\] or \[rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// Angular frequency ω of the motion \[rad/s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
}

/// How the nonlinear elements are replaced by linear gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linearization {
    /// Sinusoidal (describing functions) or Gaussian (statistical linearisation).
    #[serde(default)]
    pub excitation: Excitation,
    /// Default deflection amplitude or RMS of every nonlinear element \[m\] or \[rad\].
    #[serde(default = "default_amplitude")]
    pub amplitude: f64,
    /// Default angular frequency of the motion \[rad/s\].
    #[serde(default = "default_frequency")]
    pub frequency: f64,
    /// Per-element operating points, by element name.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub elements: BTreeMap<String, Operating>,
    /// Equivalent linear quantities imposed in place of the element's own (the report's
    /// linearisation case (c) imposes a conicity): `"<element>.<quantity>"` for one element or
    /// `"*.<quantity>"` for every element that has the quantity. Wheel/rail elements:
    /// `conicity` \[-\], `gravitational_stiffness` \[N/m\], `contact_angle_slope` \[rad/m\],
    /// `roll_slope` \[rad/m\]; one-coordinate elements: their equivalent `stiffness` \[N/m\] and
    /// `damping` \[N·s/m\] (or per radian).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub overrides: BTreeMap<String, f64>,
}

/// The default deflection amplitude of nonlinear elements for linearisation \[m\]: 1/8 in, a
/// typical suspension deflection amplitude near hunting onset. The one source of this default
/// (Python, C and the CLI read it from here).
pub const DEFAULT_AMPLITUDE: f64 = 3.175e-3;

/// The default angular frequency of the motion for linearisation \[rad/s\]: 2 Hz, the order of
/// freight-car truck hunting frequencies.
pub const DEFAULT_FREQUENCY: f64 = 2.0 * PI * 2.0;

fn default_amplitude() -> f64 {
    DEFAULT_AMPLITUDE
}

fn default_frequency() -> f64 {
    DEFAULT_FREQUENCY
}

impl Default for Linearization {
    fn default() -> Self {
        Linearization {
            excitation: Excitation::Sinusoidal,
            amplitude: default_amplitude(),
            frequency: default_frequency(),
            elements: BTreeMap::new(),
            overrides: BTreeMap::new(),
        }
    }
}

/// Quantities an override may name, per element kind.
const WHEEL_RAIL_QUANTITIES: [&str; 4] = [
    "conicity",
    "gravitational_stiffness",
    "contact_angle_slope",
    "roll_slope",
];
const SCALAR_QUANTITIES: [&str; 2] = ["stiffness", "damping"];

impl Linearization {
    /// The value imposed on quantity `quantity` of element `element`, if any (a named override
    /// wins over a `"*"` one).
    pub fn override_of(&self, element: &str, quantity: &str) -> Option<f64> {
        self.overrides
            .get(&format!("{element}.{quantity}"))
            .or_else(|| self.overrides.get(&format!("*.{quantity}")))
            .copied()
    }

    /// Check that every override names a known element (or `*`) and a quantity that element
    /// has, with a finite value.
    fn check_overrides(&self, model: &CompiledModel) -> Result<()> {
        for (key, value) in &self.overrides {
            let bad = |why: String| {
                CoreError::InvalidModel(format!("linearisation override {key:?}: {why}"))
            };
            // Element names may hold dots (`front_truck.leading_contact`); quantities do not.
            let (element, quantity) = key.rsplit_once('.').ok_or_else(|| {
                bad("write it as \"<element>.<quantity>\" or \"*.<quantity>\"".into())
            })?;
            if !value.is_finite() {
                return Err(bad(format!("value {value} must be finite")));
            }
            let known = |e: &Resolved| match e {
                Resolved::WheelRail { .. } => WHEEL_RAIL_QUANTITIES.contains(&quantity),
                Resolved::Scalar { .. } => SCALAR_QUANTITIES.contains(&quantity),
            };
            let ok = if element == "*" {
                model.elements.iter().any(known)
            } else {
                match model.element_names.iter().position(|n| n == element) {
                    None => return Err(bad(format!("unknown element {element:?}"))),
                    Some(i) => known(&model.elements[i]),
                }
            };
            if !ok {
                return Err(bad(format!(
                    "no element there has a quantity {quantity:?} (wheel/rail: {}; others: {})",
                    WHEEL_RAIL_QUANTITIES.join(", "),
                    SCALAR_QUANTITIES.join(", ")
                )));
            }
        }
        Ok(())
    }
}

/// The linear parameters of wheel/rail element `name` as `lin` linearises it: the describing
/// functions (or the numbers) at its operating point, then any overrides.
///
/// # Errors
/// `InvalidModel` for a bad operating point or an amplitude beyond the geometry table.
pub fn wheel_rail_linear_params(
    name: &str,
    element: &WheelRailLaw,
    lin: &Linearization,
) -> Result<WheelRailParams> {
    let op = lin.elements.get(name).copied().unwrap_or_default();
    let amp = op.amplitude.unwrap_or(lin.amplitude);
    let freq = op.frequency.unwrap_or(lin.frequency);
    let p = wheel_rail_gains_at(name, element, lin.excitation, amp, freq)?;
    let set = |own: f64, quantity: &str| lin.override_of(name, quantity).unwrap_or(own);
    Ok(WheelRailParams {
        conicity: set(p.conicity, "conicity"),
        gravitational_stiffness: set(p.gravitational_stiffness, "gravitational_stiffness"),
        contact_angle_slope: set(p.contact_angle_slope, "contact_angle_slope"),
        roll_slope: set(p.roll_slope, "roll_slope"),
        ..p
    })
}

/// Wheel/rail element `name`'s describing-function parameters for `excitation` at amplitude (or
/// RMS) `amp` \[m\] and angular frequency `freq` \[rad/s\], before overrides.
fn wheel_rail_gains_at(
    name: &str,
    element: &WheelRailLaw,
    excitation: Excitation,
    amp: f64,
    freq: f64,
) -> Result<WheelRailParams> {
    if !element.is_linear() {
        check_operating(name, amp, freq)?;
    }
    element.gains(excitation, amp).map_err(|e| {
        CoreError::InvalidModel(format!(
            "linearisation of {name}: geometry at amplitude {amp} m: {e}"
        ))
    })
}

/// The equivalent linear quantities of nonlinear element `name` (`element`) that an iterative
/// analysis reports: a one-coordinate element's (stiffness, damping) for `excitation` at amplitude
/// (or RMS) `amplitude` \[m\] or \[rad\] and angular frequency `frequency` \[rad/s\], a wheel/rail
/// element's linear parameters as `lin` linearises it; overrides of `lin` win either way.
///
/// # Errors
/// As [`wheel_rail_linear_params`] and the element's describing function.
pub(crate) fn equivalent_quantities(
    name: &str,
    element: &Resolved,
    excitation: Excitation,
    amplitude: f64,
    frequency: f64,
    lin: &Linearization,
) -> Result<Vec<(&'static str, f64)>> {
    Ok(match element {
        Resolved::Scalar { law, .. } => {
            let (k, c) = law.equivalent_gains(excitation, amplitude, frequency)?;
            vec![
                ("stiffness", lin.override_of(name, "stiffness").unwrap_or(k)),
                ("damping", lin.override_of(name, "damping").unwrap_or(c)),
            ]
        }
        Resolved::WheelRail { element, .. } => {
            let p = wheel_rail_linear_params(name, element, lin)?;
            vec![
                ("conicity", p.conicity),
                ("gravitational_stiffness", p.gravitational_stiffness),
                ("contact_angle_slope", p.contact_angle_slope),
                ("roll_slope", p.roll_slope),
            ]
        }
    })
}

/// Add `g · a ⊗ b` to the dense n×n matrix `m`.
fn add_outer(m: &mut [f64], n: usize, a: &Sparse, b: &Sparse, g: f64) {
    if g == 0.0 {
        return;
    }
    for &(i, ci) in a {
        for &(j, cj) in b {
            m[i * n + j] += g * ci * cj;
        }
    }
}

/// The linearised matrices of a compiled model.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearMatrices {
    /// Number of DOFs n.
    pub n: usize,
    /// Mass matrix M, row-major n×n.
    pub mass: Vec<f64>,
    /// Damping matrix C(V), row-major n×n.
    pub damping: Vec<f64>,
    /// Stiffness matrix K(V), row-major n×n (not symmetric: creep forces are circulatory).
    pub stiffness: Vec<f64>,
}

fn check_operating(name: &str, amplitude: f64, frequency: f64) -> Result<()> {
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(CoreError::InvalidModel(format!(
            "linearisation of {name}: amplitude {amplitude} must be > 0"
        )));
    }
    if !(frequency.is_finite() && frequency > 0.0) {
        return Err(CoreError::InvalidModel(format!(
            "linearisation of {name}: frequency {frequency} must be > 0"
        )));
    }
    Ok(())
}

/// A model linearised at its operating points: M, K, and C(V) = C₀ + C₁/V, with M⁻¹K, M⁻¹C₀ and
/// M⁻¹C₁ factored once, so that matrices at many speeds cost one scaled sum each.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    n: usize,
    mass: Vec<f64>,
    stiffness: Vec<f64>,
    damping_fixed: Vec<f64>,
    damping_per_speed: Vec<f64>,
    minv_k: Vec<f64>,
    minv_c0: Vec<f64>,
    minv_c1: Vec<f64>,
}

fn check_speed(speed: f64) -> Result<()> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(CoreError::InvalidInput {
            name: "speed",
            value: speed,
            reason: "must be finite and > 0",
        });
    }
    Ok(())
}

impl LinearModel {
    /// Number of DOFs n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// M⁻¹C₁ (n×n, row-major) \[1/s · m/s\]: the creep damping per unit of 1/V, so that the lower
    /// right block of the state matrix is −M⁻¹(C₀ + C₁/V) and its speed derivative M⁻¹C₁/V².
    pub fn minv_damping_per_speed(&self) -> &[f64] {
        &self.minv_c1
    }

    /// M, C(V) and K(V) at forward speed `speed` \[m/s\].
    pub fn matrices(&self, speed: f64) -> Result<LinearMatrices> {
        check_speed(speed)?;
        let damping = self
            .damping_fixed
            .iter()
            .zip(&self.damping_per_speed)
            .map(|(c0, c1)| c0 + c1 / speed)
            .collect();
        Ok(LinearMatrices {
            n: self.n,
            mass: self.mass.clone(),
            damping,
            stiffness: self.stiffness.clone(),
        })
    }

    /// The first-order state matrix A (2n×2n, row-major) of x = \[q, q̇\] at speed `speed` \[m/s\],
    /// written into `a` (resized as needed).
    pub fn state_matrix_into(&self, speed: f64, a: &mut Vec<f64>) -> Result<()> {
        check_speed(speed)?;
        let n = self.n;
        let s = 2 * n;
        a.clear();
        a.resize(s * s, 0.0);
        let inv_v = 1.0 / speed;
        for i in 0..n {
            a[i * s + n + i] = 1.0;
            let row = &mut a[(n + i) * s..(n + i + 1) * s];
            for j in 0..n {
                row[j] = -self.minv_k[i * n + j];
                row[n + j] = -(self.minv_c0[i * n + j] + self.minv_c1[i * n + j] * inv_v);
            }
        }
        Ok(())
    }

    /// The first-order state matrix A (2n×2n, row-major) of x = \[q, q̇\] at speed `speed` \[m/s\].
    pub fn state_matrix(&self, speed: f64) -> Result<Vec<f64>> {
        let mut a = Vec::new();
        self.state_matrix_into(speed, &mut a)?;
        Ok(a)
    }
}

impl CompiledModel {
    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.dof_names.len()
    }

    /// Replace every element by its linear gains at the operating points `lin` says (the geometry
    /// describing functions and the friction and clearance gains do not depend on speed).
    pub fn linearise(&self, lin: &Linearization) -> Result<LinearModel> {
        // One assembly of the gains: a `Linearizer` used once, at the linearisation's own
        // operating points and frequency.
        Linearizer::new(self, lin)?.linearise(lin.frequency, &[])
    }

    /// M, C(V) and K(V) at forward speed `speed` \[m/s\] with the nonlinear elements linearised as
    /// `lin` says.
    pub fn linear_matrices(&self, speed: f64, lin: &Linearization) -> Result<LinearMatrices> {
        check_speed(speed)?;
        self.linearise(lin)?.matrices(speed)
    }

    /// The first-order state matrix A (2n×2n, row-major) of x = \[q, q̇\] at speed `speed` \[m/s\].
    pub fn state_matrix(&self, speed: f64, lin: &Linearization) -> Result<Vec<f64>> {
        check_speed(speed)?;
        self.linearise(lin)?.state_matrix(speed)
    }
}

/// The gains of one element at its last operating point, kept by [`Linearizer`].
#[derive(Debug, Clone, Copy)]
enum CachedGains {
    /// A one-coordinate element's equivalent stiffness \[N/m\] and damping \[N·s/m\] (overrides
    /// applied).
    Scalar(f64, f64),
    /// A wheel/rail element's stiffness and creep-damping-per-speed gains (rows lateral, yaw,
    /// torsion) at V = 1 \[N/m, N·m/rad; N·s/m·(m/s)\].
    WheelRail([[f64; 3]; 3], [[f64; 3]; 3]),
}

/// A compiled model prepared for many linearisations that differ only in the operating points
/// of some elements (the quasi-linear analysis's fixed-point iterations): the linearisation's
/// names and overrides are checked and resolved once, the mass matrix is factored once, and the
/// gains of an element whose operating amplitude \[m\] and frequency \[rad/s\] did not change
/// since the last call are reused. Each result is bit for bit the one of
/// [`CompiledModel::linearise`] with the same operating points.
#[derive(Debug)]
pub struct Linearizer<'a> {
    model: &'a CompiledModel,
    lin: Linearization,
    /// Per element: its own operating point in `lin`, if any.
    base: Vec<Option<Operating>>,
    /// Per element: the overrides (`stiffness`, `damping` or the four wheel/rail quantities).
    overrides: Vec<[Option<f64>; 4]>,
    chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    /// Per element: (amplitude, frequency) bits and the gains there.
    cache: Vec<Option<(u64, u64, CachedGains)>>,
    ops: Vec<(f64, f64)>,
    /// Per element: the sinusoidal motion \[(y, ψ, ϑ) complex amplitudes, speed\] of a wheel/rail
    /// element for the describing function of its creep saturation, if set
    /// ([`Self::set_creep_motion`]), and the gains of the last linearisation there.
    creep: Vec<Option<([C64; 3], f64)>>,
    creep_gains: Vec<Option<CreepGains>>,
}

impl<'a> Linearizer<'a> {
    /// Prepare `model` for linearisations as `lin` says (its per-element operating points and
    /// overrides; [`Self::linearise`] may then change operating points per call).
    ///
    /// # Errors
    /// `InvalidModel` for an unknown element or override, or a mass matrix that is not positive
    /// definite (as [`CompiledModel::linearise`]).
    pub fn new(model: &'a CompiledModel, lin: &Linearization) -> Result<Self> {
        for name in lin.elements.keys() {
            if !model.element_names.iter().any(|e| e == name) {
                return Err(CoreError::InvalidModel(format!(
                    "linearisation names unknown element {name:?}"
                )));
            }
        }
        lin.check_overrides(model)?;
        let n = model.n();
        let chol = DMatrix::from_row_slice(n, n, &model.mass)
            .cholesky()
            .ok_or_else(|| {
                CoreError::InvalidModel("the mass matrix is not positive definite".into())
            })?;
        let base = model
            .element_names
            .iter()
            .map(|name| lin.elements.get(name).copied())
            .collect();
        let overrides = model
            .element_names
            .iter()
            .zip(&model.elements)
            .map(|(name, e)| {
                let q = |quantity: &str| lin.override_of(name, quantity);
                match e {
                    Resolved::Scalar { .. } => [q("stiffness"), q("damping"), None, None],
                    Resolved::WheelRail { .. } => [
                        q("conicity"),
                        q("gravitational_stiffness"),
                        q("contact_angle_slope"),
                        q("roll_slope"),
                    ],
                }
            })
            .collect();
        Ok(Linearizer {
            model,
            lin: lin.clone(),
            base,
            overrides,
            chol,
            cache: vec![None; model.elements.len()],
            ops: Vec::new(),
            creep: vec![None; model.elements.len()],
            creep_gains: vec![None; model.elements.len()],
        })
    }

    /// Set (or clear, `None`) the sinusoidal motion of wheel/rail element `index` for the
    /// describing function of its creep saturation: the complex amplitudes of its (y, ψ, ϑ)
    /// \[m, rad, rad\] and the forward speed \[m/s\] (the frequency is the element's operating
    /// frequency of each [`Self::linearise`]). With a motion set, an element with a saturating
    /// creep law is linearised with [`WheelRailLaw::creep_gains`] and
    /// [`wheel_rail_gains_saturated`]; without one (the default), with its linear creep
    /// coefficients. Other elements ignore it.
    ///
    /// # Errors
    /// `InvalidArgument` for an element index out of range.
    pub fn set_creep_motion(
        &mut self,
        index: usize,
        motion: Option<([C64; 3], f64)>,
    ) -> Result<()> {
        let n = self.creep.len();
        let slot = self.creep.get_mut(index).ok_or_else(|| {
            CoreError::InvalidArgument(format!(
                "linearisation: element index {index} out of range (the model has {n} elements)"
            ))
        })?;
        *slot = motion;
        Ok(())
    }

    /// The creep gains of element `index` at the last [`Self::linearise`] (`None` when it was
    /// linearised with its linear creep coefficients).
    pub fn creep_gains(&self, index: usize) -> Option<CreepGains> {
        self.creep_gains.get(index).copied().flatten()
    }

    /// The linear model with the default frequency `frequency` \[rad/s\] (in place of the
    /// linearisation's own) and the operating points `operating` = (element index, amplitude
    /// \[m\] or \[rad\], frequency \[rad/s\]) in place of the elements' own; as
    /// [`CompiledModel::linearise`] of the linearisation so changed.
    ///
    /// # Errors
    /// `InvalidModel` for a bad operating point or an amplitude beyond a geometry table;
    /// `InvalidArgument` for an element index out of range.
    pub fn linearise(
        &mut self,
        frequency: f64,
        operating: &[(usize, f64, f64)],
    ) -> Result<LinearModel> {
        let model = self.model;
        let lin = &self.lin;
        self.ops.clear();
        self.ops.extend(self.base.iter().map(|op| {
            let op = op.unwrap_or_default();
            (
                op.amplitude.unwrap_or(lin.amplitude),
                op.frequency.unwrap_or(frequency),
            )
        }));
        for &(i, amp, freq) in operating {
            let slot = self.ops.get_mut(i).ok_or_else(|| {
                CoreError::InvalidArgument(format!(
                    "linearisation: element index {i} out of range (the model has {} elements)",
                    model.elements.len()
                ))
            })?;
            *slot = (amp, freq);
        }
        let n = model.n();
        let mut c0 = vec![0.0; n * n];
        let mut c1 = vec![0.0; n * n];
        let mut k = vec![0.0; n * n];
        for (i, (name, e)) in model.element_names.iter().zip(&model.elements).enumerate() {
            let (amp, freq) = self.ops[i];
            let key = (amp.to_bits(), freq.to_bits());
            let cached = match self.cache[i] {
                Some((a, f, g)) if (a, f) == key => Some(g),
                _ => None,
            };
            let ov = &self.overrides[i];
            match e {
                Resolved::Scalar { coordinate, law } => {
                    let (ke, ce) = match cached {
                        Some(CachedGains::Scalar(ke, ce)) => (ke, ce),
                        _ => {
                            if !law.is_linear() {
                                check_operating(name, amp, freq)?;
                            }
                            let (ke, ce) = law.equivalent_gains(lin.excitation, amp, freq)?;
                            let g = (ov[0].unwrap_or(ke), ov[1].unwrap_or(ce));
                            self.cache[i] = Some((key.0, key.1, CachedGains::Scalar(g.0, g.1)));
                            g
                        }
                    };
                    add_outer(&mut k, n, coordinate, coordinate, ke);
                    add_outer(&mut c0, n, coordinate, coordinate, ce);
                }
                Resolved::WheelRail {
                    lateral,
                    yaw,
                    torsion,
                    element,
                    ..
                } => {
                    let motion = self.creep[i].filter(|_| element.creep_law.saturates());
                    self.creep_gains[i] = None;
                    let (kw, cw) = match cached {
                        Some(CachedGains::WheelRail(kw, cw)) if motion.is_none() => (kw, cw),
                        _ => {
                            let p = wheel_rail_gains_at(name, element, lin.excitation, amp, freq)?;
                            let p = WheelRailParams {
                                conicity: ov[0].unwrap_or(p.conicity),
                                gravitational_stiffness: ov[1].unwrap_or(p.gravitational_stiffness),
                                contact_angle_slope: ov[2].unwrap_or(p.contact_angle_slope),
                                roll_slope: ov[3].unwrap_or(p.roll_slope),
                                ..p
                            };
                            // K does not depend on V and C is C₁/V: the gains at V = 1 give C₁
                            // (with creep saturation too, its gains G fixed at the motion's V).
                            if let Some((coordinates, speed)) = motion {
                                let m = CreepMotion {
                                    coordinates,
                                    frequency: freq,
                                    speed,
                                };
                                let g = element.creep_gains(&p, &m).map_err(|e| {
                                    CoreError::InvalidModel(format!(
                                        "linearisation of {name}: creep describing function: {e}"
                                    ))
                                })?;
                                self.creep_gains[i] = Some(g);
                                self.cache[i] = None;
                                wheel_rail_gains_saturated(&p, 1.0, &g)
                            } else {
                                let (kw, cw) = wheel_rail_gains(&p, 1.0);
                                self.cache[i] =
                                    Some((key.0, key.1, CachedGains::WheelRail(kw, cw)));
                                (kw, cw)
                            }
                        }
                    };
                    let rows: [Option<&Sparse>; 3] = [Some(lateral), Some(yaw), torsion.as_ref()];
                    for (a, ra) in rows.iter().enumerate() {
                        let Some(ra) = ra else { continue };
                        for (b, rb) in rows.iter().enumerate() {
                            let Some(rb) = rb else { continue };
                            add_outer(&mut k, n, ra, rb, kw[a][b]);
                            add_outer(&mut c1, n, ra, rb, cw[a][b]);
                        }
                    }
                }
            }
        }
        let chol = &self.chol;
        let solve = |x: &[f64]| -> Vec<f64> {
            let sol = chol.solve(&DMatrix::from_row_slice(n, n, x));
            let mut out = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    out[i * n + j] = sol[(i, j)];
                }
            }
            out
        };
        Ok(LinearModel {
            n,
            minv_k: solve(&k),
            minv_c0: solve(&c0),
            minv_c1: solve(&c1),
            mass: model.mass.clone(),
            stiffness: k,
            damping_fixed: c0,
            damping_per_speed: c1,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::model::{ConstraintFunctions, Model};

    use crate::elements::wheel_rail::tests::{linear_table, params};

    #[test]
    fn wheel_rail_gains_equal_the_creep_forces_of_each_wheel() {
        // Creepages of the right and left wheel written from the kinematics of a wheelset at
        // (y, ψ) moving at (ẏ, ψ̇) with roll φ_w = σ·y, radii r₀ ± λy and contact angles
        // δ₀ ± Δ'y/2 (to first order, spin with the centred radius), then Kalker's forces per wheel
        // summed into generalised forces, against −K q − C q̇ of the gains.
        let p = params();
        let c = p.creep;
        let (l, r0, lam, v) = (p.contact_half_spacing, p.rolling_radius, p.conicity, 23.0);
        let delta0 = 0.05;
        let (y, psi, yd, psid) = (1.3e-3, -0.7e-3, 0.021, -0.013);
        let roll_rate = p.roll_slope * yd;
        let (d_r, d_l) = (
            delta0 + 0.5 * p.contact_angle_slope * y,
            delta0 - 0.5 * p.contact_angle_slope * y,
        );
        // Contact-point velocity of the wheel material, relative to the rail, divided by V.
        let xi_r = (-l * psid - v * (r0 + lam * y) / r0 + v) / v;
        let xi_l = (l * psid - v * (r0 - lam * y) / r0 + v) / v;
        let eta = (yd - r0 * roll_rate) / v - psi;
        let phi_r = psid / v - d_r / r0;
        let phi_l = psid / v + d_l / r0;
        let force = |xi: f64, phi: f64| {
            (
                -c.f11 * xi,
                -c.f22 * eta - c.f23 * phi,
                c.f23 * eta - c.f33 * phi,
            )
        };
        let (fx_r, fy_r, mz_r) = force(xi_r, phi_r);
        let (fx_l, fy_l, mz_l) = force(xi_l, phi_l);
        let qy = fy_r + fy_l - p.gravitational_stiffness * y;
        // Longitudinal forces at y = ±l give the yaw moment l·(F_xL − F_xR) about z (down).
        let qpsi = l * (fx_l - fx_r) + mz_r + mz_l - p.gravitational_yaw_stiffness * psi;
        let (k, d) = wheel_rail_gains(&p, v);
        let gy = -(k[0][0] * y + k[0][1] * psi + d[0][0] * yd + d[0][1] * psid);
        let gpsi = -(k[1][0] * y + k[1][1] * psi + d[1][0] * yd + d[1][1] * psid);
        assert!((gy - qy).abs() < 1e-9 * qy.abs().max(1.0), "{gy} vs {qy}");
        assert!(
            (gpsi - qpsi).abs() < 1e-9 * qpsi.abs().max(1.0),
            "{gpsi} vs {qpsi}"
        );
    }

    fn wheelset_model(geometry: Option<ConstraintFunctions>, p: &WheelRailParams) -> Model {
        let numbers = geometry.is_none();
        let num = |x: f64| if numbers { x } else { 0.0 };
        // The restrained wheelset of the model tests, its wheel/rail element replaced.
        let mut m = Model::from_toml(crate::model::tests::WHEELSET).unwrap();
        m.elements.pop();
        m.elements.push(crate::model::Element::WheelRail {
            name: "contact".into(),
            lateral: [("ws.lateral".to_string(), 1.0)].into_iter().collect(),
            yaw: [("ws.yaw".to_string(), 1.0)].into_iter().collect(),
            torsion: None,
            creep: p.creep,
            creep_scale: 1.0,
            conicity: num(p.conicity),
            rolling_radius: p.rolling_radius,
            contact_half_spacing: p.contact_half_spacing,
            gravitational_stiffness: num(p.gravitational_stiffness),
            gravitational_yaw_stiffness: p.gravitational_yaw_stiffness,
            contact_angle_slope: num(p.contact_angle_slope),
            roll_slope: num(p.roll_slope),
            geometry: geometry.map(Box::new),
            contact: None,
            position: 0.0,
        });
        m
    }

    #[test]
    fn tabulated_linear_geometry_gives_the_numbers() {
        // The describing function of a linear function is its slope (any amplitude inside the
        // table, sinusoidal or Gaussian), so linear tables must give the numeric element exactly.
        let p = params();
        let g = linear_table(&p);
        let direct = wheelset_model(None, &p).compile().unwrap();
        let tabulated = wheelset_model(Some(g), &p).compile().unwrap();
        for excitation in [Excitation::Sinusoidal, Excitation::Gaussian] {
            let lin = Linearization {
                excitation,
                amplitude: 0.004,
                ..Linearization::default()
            };
            let a = direct.state_matrix(31.0, &lin).unwrap();
            let b = tabulated.state_matrix(31.0, &lin).unwrap();
            let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            for (x, z) in a.iter().zip(&b) {
                assert!((x - z).abs() < 1e-11 * scale, "{x} vs {z}");
            }
        }
        // An amplitude beyond the table is an InvalidModel error naming the element.
        let lin = Linearization {
            amplitude: 0.05,
            ..Linearization::default()
        };
        let err = tabulated.state_matrix(31.0, &lin).unwrap_err().to_string();
        assert!(err.contains("contact"), "{err}");
    }

    #[test]
    fn overrides_impose_equivalent_quantities() {
        // Linear tables (conicity 0.07) with the conicity imposed as 0.2 must equal the numeric
        // element with conicity 0.2; a spring's stiffness override replaces its gain.
        let p = params();
        let g = linear_table(&p);
        let tabulated = wheelset_model(Some(g), &p).compile().unwrap();
        let imposed = WheelRailParams { conicity: 0.2, ..p };
        let mut direct = wheelset_model(None, &imposed);
        if let crate::model::Element::Spring { stiffness, .. } = &mut direct.elements[0] {
            *stiffness = 7.0e5;
        }
        let direct = direct.compile().unwrap();
        let mut lin = Linearization::default();
        lin.overrides.insert("*.conicity".into(), 0.2);
        lin.overrides.insert("ky.stiffness".into(), 7.0e5);
        let a = direct
            .state_matrix(31.0, &Linearization::default())
            .unwrap();
        let b = tabulated.state_matrix(31.0, &lin).unwrap();
        let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        for (x, z) in a.iter().zip(&b) {
            assert!((x - z).abs() < 1e-11 * scale, "{x} vs {z}");
        }
        for key in ["nobody.conicity", "ky.conicity", "*.colour", "conicity"] {
            let mut bad = Linearization::default();
            bad.overrides.insert(key.into(), 0.1);
            let err = tabulated.linearise(&bad).unwrap_err().to_string();
            assert!(err.contains(key), "{key}: {err}");
        }
    }

    #[test]
    fn overrides_name_elements_with_dots() {
        // The vehicles' element names hold dots ("truck.lateral_friction_left"): the quantity is
        // what follows the last one.
        let m = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .and_then(|m| m.compile())
            .unwrap();
        let name = "truck.lateral_friction_left";
        assert!(m.element_names.iter().any(|n| n == name));
        let mut lin = Linearization::default();
        lin.overrides.insert(format!("{name}.damping"), 0.0);
        m.linearise(&lin).unwrap();
        lin.overrides.insert(format!("{name}.colour"), 0.0);
        let err = m.linearise(&lin).unwrap_err().to_string();
        assert!(err.contains("colour"), "{err}");
    }

    #[test]
    fn tabulated_geometry_excludes_the_numbers() {
        let p = params();
        let y = vec![-0.01, 0.0, 0.01];
        let g = ConstraintFunctions {
            delta_r: vec![-1e-3, 0.0, 1e-3],
            contact_angle_difference: vec![0.0; 3],
            roll: vec![0.0; 3],
            lateral_force: vec![0.0; 3],
            right: None,
            left: None,
            y,
        };
        let mut m = wheelset_model(Some(g.clone()), &p);
        if let crate::model::Element::WheelRail { conicity, .. } = &mut m.elements[1] {
            *conicity = 0.05;
        }
        assert!(m
            .compile()
            .unwrap_err()
            .to_string()
            .contains("must be left at 0"));
        let mut bad = g;
        bad.roll.pop();
        assert!(wheelset_model(Some(bad), &p).compile().is_err());
    }

    #[test]
    fn speed_split_matches_direct_assembly() {
        // C(V) = C₀ + C₁/V: the matrices at two speeds differ only in the creep damping.
        let p = params();
        let m = wheelset_model(None, &p).compile().unwrap();
        let lin = Linearization::default();
        let lm = m.linearise(&lin).unwrap();
        let (k, d) = wheel_rail_gains(&p, 17.0);
        let mats = lm.matrices(17.0).unwrap();
        assert!((mats.stiffness[0] - (1.0e6 + k[0][0])).abs() < 1e-6);
        assert!((mats.damping[1] - d[0][1]).abs() < 1e-12 * d[0][1].abs());
        assert!((mats.damping[3] - d[1][1]).abs() < 1e-12 * d[1][1].abs());
        assert!(lm.matrices(0.0).is_err());
    }

    /// The prepared linearizer gives bit for bit `CompiledModel::linearise` of the same
    /// linearisation, with overrides and per-element operating points, at a first call, at a
    /// repeated one (gains reused) and after some amplitudes change.
    #[test]
    fn linearizer_matches_linearise_bit_for_bit() {
        let m = crate::model::vehicles::vehicle("ln-hopper", 6, "9dof")
            .and_then(|m| m.compile())
            .unwrap();
        let mut base = Linearization::default();
        base.overrides.insert("*.roll_slope".into(), 0.3);
        let first = m.element_names[0].clone();
        base.elements.insert(
            first,
            Operating {
                amplitude: Some(2e-3),
                frequency: None,
            },
        );
        let nonlinear: Vec<usize> = m
            .elements
            .iter()
            .enumerate()
            .filter(|(_, e)| match e {
                Resolved::Scalar { law, .. } => !law.is_linear(),
                Resolved::WheelRail { element, .. } => !element.is_linear(),
            })
            .map(|(i, _)| i)
            .collect();
        assert!(
            nonlinear.len() >= 4,
            "the 9 DOF car has its four wheelsets nonlinear"
        );
        let mut l = Linearizer::new(&m, &base).unwrap();
        for (scale, w) in [(1.0, 12.0), (1.0, 12.0), (1.7, 12.0), (1.7, 9.5)] {
            let ops: Vec<(usize, f64, f64)> = nonlinear
                .iter()
                .enumerate()
                .map(|(k, &i)| (i, scale * (1e-3 + 5e-4 * k as f64), w))
                .collect();
            let mut lin = base.clone();
            lin.frequency = w;
            for &(i, a, f) in &ops {
                lin.elements.insert(
                    m.element_names[i].clone(),
                    Operating {
                        amplitude: Some(a),
                        frequency: Some(f),
                    },
                );
            }
            assert_eq!(l.linearise(w, &ops).unwrap(), m.linearise(&lin).unwrap());
        }
        assert!(l.linearise(1.0, &[(m.elements.len(), 1e-3, 1.0)]).is_err());
        let mut bad = base.clone();
        bad.overrides.insert("nowhere.conicity".into(), 0.1);
        assert!(Linearizer::new(&m, &bad).is_err());
    }
}
