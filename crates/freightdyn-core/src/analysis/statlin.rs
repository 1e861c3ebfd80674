//! Statistical linearisation: the stationary random response of a nonlinear model to track
//! inputs given as spectra (the report's "Statistical Linearization Analysis", chapters 2 and 5).
//!
//! Every nonlinear element is replaced by its Gaussian equivalent gains
//! ([`crate::elements::scalar`] for one-coordinate elements: Booton's E\[f·d\]/σ², the Jenkins
//! element's narrow-band gain; the wheel/rail element's geometry and flange describing functions
//! for a Gaussian lateral displacement, [`crate::elements::wheel_rail`]) at the RMS values of its
//! own coordinate, and those RMS values come from the random response of the equivalent linear
//! system ([`super::response`]). The fixed point
//!
//! ```text
//!   σ_d,e = RMS(J_e q − r_e u),  σ_ḋ,e = RMS(J_e q̇ − r_e u̇),   gains_e = G_e(σ_d,e, σ_ḋ,e/σ_d,e)
//! ```
//!
//! (J_e the element's coordinate row, r_e u the track input in that coordinate: a wheel/rail
//! element's geometry sees the displacement relative to the track centre line, y − y_a at its
//! wheelset; a profile contact's deflection is its coordinate minus the rail's vertical position)
//! is iterated from the operating point of `base` until the relative change of every RMS value
//! is below the tolerance. The update is damped in the logarithm of the RMS values,
//! σ ← σ^(1−r)·σ_new^r, and the relaxation r halves (down to 1/64) whenever the change does not
//! shrink.
//!
//! The RMS values come from either
//!
//! * the one-sided input cross-spectral matrix on a frequency grid (the response PSD integrated by
//!   the trapezoidal rule; the inputs act at every wheelset with its delay), or
//! * a rational spectrum given as a [`ShapingFilter`] (one input acting at one position): the
//!   covariance of the augmented state \[q, q̇, z\] from a Lyapunov equation, exact.
//!
//! At each iteration the equivalent linear system must be stable (no stationary response
//! otherwise); an unstable one, an iteration limit or a cancellation ends the analysis with the
//! last iterate kept and the reason in [`StatLinResult::error`].
//!
//! A wheel/rail element's geometry table limits its Gaussian describing functions to RMS values
//! with ±4σ inside the table ([`GeometryTail::Refuse`], the default: a consistent RMS beyond that
//! is refused). With [`GeometryTail::Hold`] the tables are continued beyond their ends by their
//! end values ([`crate::elements::wheel_rail::geometry::geometry_gains_gaussian_held`]) and the
//! expectation runs over the whole line; the simulated element has no law beyond its table (a
//! divergence event), so that continuation is a stated model, to be judged by the probability
//! the Gaussian response puts beyond the table.
//!
//! For scans of the map σ → σ′ (several fixed points of the friction gains) the elements listed
//! in [`StatLinOptions::hold`] keep their starting RMS values while the others are iterated to
//! consistency; [`StatLinResult::element_response_rms`] gives what the response returns for
//! them, so a fixed point of the whole map is where the two agree.
//!
//! With [`JenkinsClosure::BoucWen`] every Jenkins element is instead an internal hysteretic
//! coordinate z (force k_s·z), Wen's equivalent linearisation of a Bouc–Wen element
//! ([`crate::elements::friction::hysteretic`]): a frequency-dependent stiffness
//! k_s·C_e·jω/(jω − K_e) on its coordinate in every per-frequency solve, with σ_z and E\[ḋz\]
//! from the same responses iterated alongside the RMS values, and the stability checked on
//! \[q, q̇, z\] (spectra on a grid only).
//!
//! The creep forces stay linear (Kalker's coefficients, or the centred ellipse's): no element
//! defines a Gaussian gain for creep saturation, and at the small creepages of random response on
//! tangent track the law is close to linear.

use super::checks;
use super::linear::{equivalent_quantities, Excitation, Linearization, Operating};
use super::modal::{ModalWork, C64};
use super::quasilinear::should_stop;
use super::response::{
    lyapunov, output_psd, trapezoid, ForcedSystem, Output, ProfileContact, ShapingFilter,
    TrackInput, Transfer,
};
use crate::cancel::CancelToken;
use crate::elements::friction::hysteretic::{hysteretic_gain, BoucWen, WenCoefficients};
use crate::elements::scalar::ScalarLaw;
use crate::elements::wheel_rail::geometry::geometry_gains_gaussian_held;
use crate::error::{CoreError, Result};
use crate::model::compile::{CompiledModel, Resolved, Sparse};

/// The track input spectra.
#[derive(Debug, Clone, PartialEq)]
pub enum InputSpectra {
    /// The one-sided temporal input cross-spectral matrix S_jk(ω) = E\[U_j U_k*\] per rad/s
    /// (frequencies × inputs × inputs, row-major; Hermitian at each frequency) \[m²/(rad/s)\] at
    /// the angular frequencies `omega` \[rad/s\] (increasing, ≥ 0).
    Grid {
        /// Angular frequencies ω \[rad/s\].
        omega: Vec<f64>,
        /// S(ω), frequencies × inputs × inputs \[m²/(rad/s)\].
        psd: Vec<C64>,
    },
    /// A rational spatial spectrum of the one input, as a shaping filter in distance.
    Filter(ShapingFilter),
}

/// What a wheel/rail element's Gaussian describing functions do when the response reaches beyond
/// its geometry table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GeometryTail {
    /// Use the table only: RMS values with ±4σ beyond the table are evaluated at the table's
    /// limit during the iteration and a consistent RMS beyond it is refused (the result is
    /// returned with an error).
    #[default]
    Refuse,
    /// Continue every table beyond its ends by its end values (the flange's last tabulated
    /// forces and angles held) and take the expectation over the whole line.
    Hold,
}

/// How the statistical linearisation represents a Jenkins element (stick spring k_s in series
/// with a slider of break-out F).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum JenkinsClosure {
    /// A single (stiffness, damping) pair on the element's coordinate: the element library's
    /// narrow-band Rayleigh average of the sinusoidal describing function.
    #[default]
    Rayleigh,
    /// An internal hysteretic coordinate z with force k_s·z: Wen's equivalent linearisation of
    /// the Bouc–Wen element ż = ḋ − β|ḋ||z|^(n−1)z − γḋ|z|^n, β = γ = 1/(2δ_y^n), δ_y = F/k_s
    /// ([`crate::elements::friction::hysteretic`]), i.e. the frequency-dependent stiffness
    /// k_s·C_e·jω/(jω − K_e) on the element's coordinate, C_e and K_e iterated with the RMS of
    /// ḋ and z and their correlation. Needs the spectra on a frequency grid.
    BoucWen {
        /// The exponent n ≥ 1 \[-\].
        exponent: f64,
    },
}

/// The default Bouc–Wen exponent: the smallest integer n whose sinusoidal loop reproduces the
/// Jenkins element's describing function (storage and loss) within 0.1·k_s at every amplitude
/// (measured worst errors at X = δ_y: n = 4: 0.100, n = 5: 0.086, n = 1: 0.27).
pub const DEFAULT_BOUC_WEN_EXPONENT: f64 = 5.0;

/// Options of the statistical linearisation.
#[derive(Debug, Clone, PartialEq)]
pub struct StatLinOptions {
    /// Relative tolerance on every RMS value (displacement and rate of every nonlinear element)
    /// between two iterations \[-\].
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Initial relaxation r of the update in log σ (0 < r ≤ 1); it halves when the change does
    /// not shrink.
    pub relaxation: f64,
    /// Overrides, and the starting operating points: each nonlinear element starts at its own
    /// `elements` entry or the default `amplitude` (its RMS \[m\]) and `frequency` (rate RMS over
    /// displacement RMS \[rad/s\]). The excitation is always Gaussian here.
    pub base: Linearization,
    /// Vertical-profile contacts (for the `profile` input).
    pub profile: Vec<ProfileContact>,
    /// The geometry's describing functions beyond the table.
    pub geometry_tail: GeometryTail,
    /// Nonlinear elements whose RMS values stay at their starting values (`base`) instead of
    /// being iterated: for scans of the map σ → σ′ along a one-parameter family.
    pub hold: Vec<String>,
    /// The representation of the Jenkins elements (friction with a stick stiffness).
    pub jenkins_closure: JenkinsClosure,
}

impl Default for StatLinOptions {
    fn default() -> Self {
        StatLinOptions {
            tolerance: 1e-6,
            max_iterations: 200,
            relaxation: 1.0,
            base: Linearization::default(),
            profile: Vec::new(),
            geometry_tail: GeometryTail::Refuse,
            hold: Vec::new(),
            jenkins_closure: JenkinsClosure::Rayleigh,
        }
    }
}

/// The consistent random response.
#[derive(Debug, Clone, PartialEq)]
pub struct StatLinResult {
    /// Forward speed \[m/s\].
    pub speed: f64,
    /// Names of the nonlinear elements (whose gains follow their RMS values).
    pub elements: Vec<String>,
    /// RMS of each nonlinear element's coordinate (relative to the track where the track moves
    /// it) \[m\] or \[rad\].
    pub element_rms: Vec<f64>,
    /// RMS of its rate \[m/s\] or \[rad/s\] (+∞ where a white-noise input rate reaches it).
    pub element_rate_rms: Vec<f64>,
    /// RMS of each element's coordinate in the response of the last equivalent system solved
    /// \[m\] or \[rad\]: equal to `element_rms` to the tolerance at a fixed point, different for
    /// the `hold` elements (σ′ of the map σ → σ′); NaN if no response was computed.
    pub element_response_rms: Vec<f64>,
    /// The same for the rates \[m/s\] or \[rad/s\].
    pub element_response_rate_rms: Vec<f64>,
    /// Each nonlinear element's equivalent gains at the end: (quantity, value); one-coordinate
    /// elements `stiffness` \[N/m\], `damping` \[N·s/m\] (or per radian); wheel/rail elements
    /// `conicity` \[-\], `gravitational_stiffness` \[N/m\], `contact_angle_slope` \[rad/m\],
    /// `roll_slope` \[rad/m\].
    pub gains: Vec<Vec<(&'static str, f64)>>,
    /// Output names: every DOF, then every element's force.
    pub outputs: Vec<String>,
    /// Output units.
    pub units: Vec<&'static str>,
    /// RMS of each output \[unit\].
    pub rms: Vec<f64>,
    /// The angular frequencies of the PSDs \[rad/s\] (empty for a shaping filter).
    pub omega: Vec<f64>,
    /// One-sided PSD per rad/s of each output, frequencies × outputs \[unit²/(rad/s)\].
    pub psd: Vec<f64>,
    /// One-sided PSD per rad/s of each nonlinear element's coordinate, frequencies × elements.
    pub element_psd: Vec<f64>,
    /// Iterations taken (linear systems solved).
    pub iterations: usize,
    /// Largest relative RMS change at each iteration (NaN for an iterate of the hysteretic
    /// closure that was unstable and retried with half the relaxation).
    pub history: Vec<f64>,
    /// Whether the RMS values became consistent to the tolerance.
    pub converged: bool,
    /// The final linearisation (Gaussian, each nonlinear element at its RMS values).
    pub linearization: Linearization,
    /// Why the iteration stopped before consistency, if it did (the last iterate is kept).
    pub error: Option<CoreError>,
}

/// A nonlinear element and how its coordinate sees the track.
struct Tracked {
    name: String,
    row: Sparse,
    /// (input index, point index) whose input is subtracted from the coordinate.
    relative: Vec<(usize, usize)>,
    /// Largest RMS the element's Gaussian gains accept \[m\]: a quarter of a geometry table's
    /// range (the describing function needs ±4σ inside the table); +∞ otherwise and with
    /// [`GeometryTail::Hold`].
    max_rms: f64,
    /// A quarter of the geometry table's range \[m\] (+∞ without a table).
    table_quarter: f64,
    /// Index in the model's elements.
    index: usize,
    /// Kept at its starting RMS values (`StatLinOptions::hold`).
    held: bool,
    /// The Bouc–Wen element standing for it ([`JenkinsClosure::BoucWen`], Jenkins elements only).
    hysteretic: Option<BoucWen>,
}

/// What [`Solver::element_rms`] returns: deflection RMS, rate RMS, element PSDs and each
/// hysteretic element's (σ_z, ρ).
type ElementRms = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<(f64, f64)>);

/// The iterated RMS values: deflection, rate, hysteretic coordinate (NaN for elements without
/// one) and the correlation of rate and hysteretic coordinate (NaN likewise).
type State = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The damped update from `from` towards `to` with relaxation `relax`: geometric in the RMS
/// values, σ^(1−r)·σ_new^r, linear in the correlations.
fn relaxed(from: &State, to: &State, relax: f64) -> State {
    let upd = |a: f64, b: f64| {
        if a.is_nan() {
            a
        } else if !b.is_finite() || !a.is_finite() {
            b
        } else {
            let (a, b) = (a.max(RMS_FLOOR), b.max(RMS_FLOOR));
            (a.ln() + relax * (b.ln() - a.ln())).exp()
        }
    };
    let geo = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| upd(*a, *b)).collect();
    (
        geo(&from.0, &to.0),
        geo(&from.1, &to.1),
        geo(&from.2, &to.2),
        from.3
            .iter()
            .zip(&to.3)
            .map(|(a, b)| if a.is_nan() { *a } else { a + relax * (b - a) })
            .collect(),
    )
}

/// Smallest RMS used for a gain \[m\] or \[rad\] (and per second for rates): an element that does
/// not move is evaluated just off rest.
const RMS_FLOOR: f64 = 1e-12;

fn check(opts: &StatLinOptions, speed: f64) -> Result<()> {
    let pos = checks::positive;
    pos("speed", speed, "must be finite and > 0 [m/s]")?;
    checks::iteration(opts.tolerance, opts.relaxation, opts.max_iterations)?;
    Ok(())
}

fn dot(s: &Sparse, x: &[C64], stride: usize, col: usize) -> C64 {
    s.iter()
        .fold(C64::new(0.0, 0.0), |a, &(i, c)| a + x[i * stride + col] * c)
}

/// The statistical-linearisation solver for one model, speed and input set.
struct Solver<'a> {
    model: &'a CompiledModel,
    speed: f64,
    inputs: &'a [TrackInput],
    spectra: &'a InputSpectra,
    opts: &'a StatLinOptions,
    tracked: Vec<Tracked>,
    work: ModalWork,
    a: Vec<f64>,
}

impl<'a> Solver<'a> {
    fn new(
        model: &'a CompiledModel,
        speed: f64,
        inputs: &'a [TrackInput],
        spectra: &'a InputSpectra,
        opts: &'a StatLinOptions,
    ) -> Result<Self> {
        check(opts, speed)?;
        let ni = inputs.len();
        match spectra {
            InputSpectra::Grid { omega, psd } => {
                if omega.len() < 2 {
                    return Err(CoreError::InvalidArgument(format!(
                        "input spectra: the frequency grid needs at least 2 frequencies, got {}",
                        omega.len()
                    )));
                }
                let increasing = omega.windows(2).all(|w| w[1] > w[0]) && omega[0] >= 0.0;
                if !increasing {
                    return Err(CoreError::InvalidArgument(
                        "input spectra: omega must increase strictly from >= 0 [rad/s]".into(),
                    ));
                }
                if psd.len() != omega.len() * ni * ni {
                    return Err(CoreError::InvalidArgument(format!(
                        "input spectra: {} PSD entries, expected frequencies × inputs × inputs = {}",
                        psd.len(),
                        omega.len() * ni * ni
                    )));
                }
                if psd.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                    return Err(CoreError::InvalidArgument(
                        "input spectra: every PSD entry must be finite".into(),
                    ));
                }
            }
            InputSpectra::Filter(_) => {
                if ni != 1 {
                    return Err(CoreError::InvalidArgument(format!(
                        "a shaping filter describes one input, got {ni} inputs"
                    )));
                }
            }
        }
        // Point order of the forced system: wheel/rail elements in model order for the lateral
        // inputs, the profile contacts in the order given for the profile.
        let mut tracked = Vec::new();
        let mut wr_index = 0usize;
        for (index, (name, e)) in model.element_names.iter().zip(&model.elements).enumerate() {
            let (row, linear, wheel_rail) = match e {
                Resolved::Scalar { coordinate, law } => (coordinate, law.is_linear(), false),
                Resolved::WheelRail {
                    lateral, element, ..
                } => (lateral, element.is_linear(), true),
            };
            let mut relative = Vec::new();
            for (j, input) in inputs.iter().enumerate() {
                match input {
                    TrackInput::Alignment if wheel_rail => relative.push((j, wr_index)),
                    TrackInput::Profile if !wheel_rail => {
                        if let Some(p) = opts.profile.iter().position(|c| c.element == *name) {
                            relative.push((j, p));
                        }
                    }
                    _ => {}
                }
            }
            if wheel_rail {
                wr_index += 1;
            }
            let table_quarter = match e {
                Resolved::WheelRail { element, .. } => {
                    element.geometry.as_ref().map_or(f64::INFINITY, |g| {
                        let lo = g.y.first().copied().unwrap_or(0.0).abs();
                        let hi = g.y.last().copied().unwrap_or(0.0).abs();
                        0.25 * lo.min(hi) * (1.0 - 1e-9)
                    })
                }
                Resolved::Scalar { .. } => f64::INFINITY,
            };
            let max_rms = match opts.geometry_tail {
                GeometryTail::Refuse => table_quarter,
                GeometryTail::Hold => f64::INFINITY,
            };
            let hysteretic = match (opts.jenkins_closure, e) {
                (
                    JenkinsClosure::BoucWen { exponent },
                    Resolved::Scalar {
                        law: ScalarLaw::Jenkins(ks, surface),
                        ..
                    },
                ) if surface.mean() > 0.0
                    && opts.base.override_of(name, "stiffness").is_none()
                    && opts.base.override_of(name, "damping").is_none() =>
                {
                    // The normal load at its mean N₀ (see the module documentation).
                    Some(BoucWen::from_jenkins(*ks, surface.mean(), exponent)?)
                }
                (JenkinsClosure::BoucWen { exponent }, _) => {
                    if !(exponent.is_finite() && exponent >= 1.0) {
                        return Err(CoreError::InvalidInput {
                            name: "bouc_wen_exponent",
                            value: exponent,
                            reason: "must be finite and >= 1 [-]",
                        });
                    }
                    None
                }
                _ => None,
            };
            if !linear {
                tracked.push(Tracked {
                    name: name.clone(),
                    row: row.clone(),
                    relative,
                    max_rms,
                    table_quarter,
                    index,
                    held: opts.hold.contains(name),
                    hysteretic,
                });
            }
        }
        if let Some(h) = opts
            .hold
            .iter()
            .find(|h| !tracked.iter().any(|t| t.name == **h))
        {
            return Err(CoreError::InvalidArgument(format!(
                "hold: {h:?} is not a nonlinear element of the model (nonlinear elements: {})",
                tracked
                    .iter()
                    .map(|t| t.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        if matches!(spectra, InputSpectra::Filter(_))
            && tracked.iter().any(|t| t.hysteretic.is_some())
        {
            return Err(CoreError::InvalidArgument(
                "the Bouc–Wen closure of the Jenkins elements needs the input spectra on a \
                 frequency grid (its hysteretic coordinates are not states of the covariance \
                 equation); give the spectrum on frequencies or use the rayleigh closure"
                    .into(),
            ));
        }
        Ok(Solver {
            model,
            speed,
            inputs,
            spectra,
            opts,
            tracked,
            work: ModalWork::new(2 * model.n()),
            a: Vec::new(),
        })
    }

    /// The Gaussian linearisation with element RMS values `sd`, `sv`.
    fn linearization(&self, sd: &[f64], sv: &[f64]) -> Result<Linearization> {
        let mut lin = self.opts.base.clone();
        lin.excitation = Excitation::Gaussian;
        for ((t, &d), &v) in self.tracked.iter().zip(sd).zip(sv) {
            // An iterate beyond a geometry table is evaluated at the table's limit (the result
            // is refused below if the consistent RMS lies beyond it).
            let d = d.max(RMS_FLOOR).min(t.max_rms);
            let w = if v.is_finite() {
                v.max(RMS_FLOOR) / d
            } else {
                lin.frequency
            };
            if self.opts.geometry_tail == GeometryTail::Hold {
                self.held_geometry(&mut lin, t, d)?;
            }
            if t.hysteretic.is_some() {
                // Its force is the hysteretic coordinate's, added per frequency.
                lin.overrides.insert(format!("{}.stiffness", t.name), 0.0);
                lin.overrides.insert(format!("{}.damping", t.name), 0.0);
            }
            lin.elements.insert(
                t.name.clone(),
                Operating {
                    // The element's own (table-only) evaluation stays inside its table; with
                    // `Hold` its geometry numbers are the overrides just set.
                    amplitude: Some(d.min(t.table_quarter)),
                    frequency: Some(w),
                },
            );
        }
        Ok(lin)
    }

    /// With [`GeometryTail::Hold`]: the held-table Gaussian gains of wheel/rail element `t` at
    /// RMS `d` \[m\] (plus its flange spring's, in k_gy) as overrides of `lin`, where the caller
    /// did not override them.
    fn held_geometry(&self, lin: &mut Linearization, t: &Tracked, d: f64) -> Result<()> {
        let Resolved::WheelRail { element, .. } = &self.model.elements[t.index] else {
            return Ok(());
        };
        let Some(g) = element.geometry.as_deref() else {
            return Ok(());
        };
        let gg = geometry_gains_gaussian_held(g, d)?;
        let mut kgy = gg.gravitational_stiffness;
        if let Some(f) = &element.flange {
            kgy += ScalarLaw::Clearance(f.clearance, f.stiffness)
                .equivalent_gains(Excitation::Gaussian, d, 1.0)?
                .0;
        }
        for (q, v) in [
            ("conicity", gg.conicity),
            ("gravitational_stiffness", kgy),
            ("contact_angle_slope", gg.contact_angle_slope),
            ("roll_slope", gg.roll_slope),
        ] {
            if self.opts.base.override_of(&t.name, q).is_none() {
                lin.overrides.insert(format!("{}.{q}", t.name), v);
            }
        }
        Ok(())
    }

    /// The largest real part of the equivalent system's eigenvalues, with its eigenvalue.
    fn rightmost(&mut self, lin: &Linearization) -> Result<C64> {
        let lm = self.model.linearise(lin)?;
        lm.state_matrix_into(self.speed, &mut self.a)?;
        let vals = self.work.eigenvalues(&self.a, 2 * lm.n(), self.speed)?;
        Ok(vals
            .into_iter()
            .max_by(|x, y| x.re.total_cmp(&y.re))
            .unwrap_or(C64::new(f64::NEG_INFINITY, 0.0)))
    }

    fn system(&self, lin: &Linearization, outputs: &[Output]) -> Result<ForcedSystem> {
        ForcedSystem::new(
            self.model,
            lin,
            self.speed,
            self.inputs,
            &self.opts.profile,
            outputs,
        )
    }

    fn dof_outputs(&self) -> Vec<Output> {
        self.model
            .dof_names
            .iter()
            .map(|d| Output::Dof { name: d.clone() })
            .collect()
    }

    /// Element-coordinate transfer functions (frequencies × elements × inputs) from the DOF
    /// transfer functions of `sys` (built with the DOF outputs).
    fn element_transfer(
        &self,
        sys: &ForcedSystem,
        omega: &[f64],
        wen: &[Option<WenCoefficients>],
    ) -> Result<Vec<C64>> {
        let t = self.transfer(sys, omega, wen)?;
        let (n, ni, ne) = (self.model.n(), self.inputs.len(), self.tracked.len());
        let delays = sys.delays();
        let mut out = vec![C64::new(0.0, 0.0); omega.len() * ne * ni];
        for (f, &w) in omega.iter().enumerate() {
            let h = &t.values[f * n * ni..(f + 1) * n * ni];
            for (e, tr) in self.tracked.iter().enumerate() {
                for j in 0..ni {
                    let mut z = dot(&tr.row, h, ni, j);
                    for &(jj, p) in &tr.relative {
                        if jj == j {
                            let tau = delays[j][p];
                            z -= C64::new((w * tau).cos(), -(w * tau).sin());
                        }
                    }
                    out[(f * ne + e) * ni + j] = z;
                }
            }
        }
        Ok(out)
    }

    /// The transfer functions of `sys` with each hysteretic element's frequency-dependent
    /// stiffness k_s·C_e·jω/(jω − K_e) on its coordinate (Wen coefficients `wen`, per tracked
    /// element) added to the dynamic stiffness.
    fn transfer(
        &self,
        sys: &ForcedSystem,
        omega: &[f64],
        wen: &[Option<WenCoefficients>],
    ) -> Result<Transfer> {
        if wen.iter().all(Option::is_none) {
            return sys.transfer(omega);
        }
        let n = self.model.n();
        sys.transfer_with(omega, |w, z| {
            for (t, c) in self.tracked.iter().zip(wen) {
                if let (Some(h), Some(c)) = (&t.hysteretic, c) {
                    let k = h.complex_stiffness(*c, w);
                    for &(i, ci) in &t.row {
                        for &(j, cj) in &t.row {
                            z[i * n + j] += k * (ci * cj);
                        }
                    }
                }
            }
        })
    }

    /// Wen's coefficients of every hysteretic element at rate RMS `sv`, hysteretic-coordinate
    /// RMS `sz` and correlation `rho` (None for the other elements).
    fn wen(&self, sv: &[f64], sz: &[f64], rho: &[f64]) -> Result<Vec<Option<WenCoefficients>>> {
        self.tracked
            .iter()
            .enumerate()
            .map(|(e, t)| {
                t.hysteretic
                    .as_ref()
                    .map(|h| h.wen_coefficients(sv[e], sz[e], rho[e]))
                    .transpose()
            })
            .collect()
    }

    /// The rightmost eigenvalue of the equivalent system with its hysteretic coordinates as
    /// states: \[q, q̇, z\], M q̈ + C q̇ + K q = −Σ J_eᵀ k_s z_e, ż_e = C_e J_e q̇ + K_e z_e; and
    /// the bound below which a real part counts as neutral, 1e-10·max|A_ij| \[1/s\] (a nearly
    /// locked joint has K_e → 0⁻: its slider offset is a neutral mode, whose eigenvalue the
    /// eigen-solver returns within round-off of zero, of either sign; the per-frequency response
    /// at ω > 0 is regular there).
    fn rightmost_hysteretic(
        &self,
        lin: &Linearization,
        wen: &[Option<WenCoefficients>],
    ) -> Result<(C64, f64)> {
        use nalgebra::DMatrix;
        let sys = self.system(lin, &self.dof_outputs())?;
        let (mass, damping, stiffness) = sys.matrices();
        let n = self.model.n();
        let hs: Vec<(&Tracked, BoucWen, WenCoefficients)> = self
            .tracked
            .iter()
            .zip(wen)
            .filter_map(|(t, c)| Some((t, t.hysteretic?, (*c)?)))
            .collect();
        let m = hs.len();
        let mut b = DMatrix::<f64>::zeros(n, m);
        for (e, (t, h, _)) in hs.iter().enumerate() {
            for &(i, c) in &t.row {
                b[(i, e)] += c * h.stiffness;
            }
        }
        let chol = DMatrix::from_row_slice(n, n, mass)
            .cholesky()
            .ok_or_else(|| {
                CoreError::InvalidModel("the mass matrix is not positive definite".into())
            })?;
        let mk = chol.solve(&DMatrix::from_row_slice(n, n, stiffness));
        let mc = chol.solve(&DMatrix::from_row_slice(n, n, damping));
        let mb = chol.solve(&b);
        let s = 2 * n + m;
        let mut a = vec![0.0; s * s];
        for i in 0..n {
            a[i * s + n + i] = 1.0;
            for j in 0..n {
                a[(n + i) * s + j] = -mk[(i, j)];
                a[(n + i) * s + n + j] = -mc[(i, j)];
            }
            for e in 0..m {
                a[(n + i) * s + 2 * n + e] = -mb[(i, e)];
            }
        }
        for (e, (t, _, c)) in hs.iter().enumerate() {
            for &(j, cj) in &t.row {
                a[(2 * n + e) * s + n + j] += c.rate * cj;
            }
            a[(2 * n + e) * s + 2 * n + e] = c.hysteretic;
        }
        let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let vals = ModalWork::new(s).eigenvalues(&a, s, self.speed)?;
        Ok((
            vals.into_iter()
                .max_by(|x, y| x.re.total_cmp(&y.re))
                .unwrap_or(C64::new(f64::NEG_INFINITY, 0.0)),
            1e-10 * scale,
        ))
    }

    /// One-sided PSD per rad/s (frequencies × elements) of each element coordinate.
    fn element_psd(&self, h: &[C64], omega: &[f64], s: &[C64]) -> Vec<f64> {
        let (ni, ne) = (self.inputs.len(), self.tracked.len());
        let mut out = vec![0.0; omega.len() * ne];
        for f in 0..omega.len() {
            let sf = &s[f * ni * ni..(f + 1) * ni * ni];
            for e in 0..ne {
                let he = &h[(f * ne + e) * ni..(f * ne + e + 1) * ni];
                let mut acc = C64::new(0.0, 0.0);
                for j in 0..ni {
                    for k in 0..ni {
                        acc += he[j] * sf[j * ni + k] * he[k].conj();
                    }
                }
                out[f * ne + e] = acc.re.max(0.0);
            }
        }
        out
    }

    /// The element RMS values (displacement, rate) of the equivalent system `lin` (with the
    /// hysteretic elements' Wen coefficients `wen`), the element PSDs on the grid (empty for the
    /// filter), and each hysteretic element's (σ_z, ρ): the RMS of its hysteretic coordinate
    /// z = C_e·jω/(jω − K_e)·d and the correlation E\[ḋz\]/(σ_ḋ·σ_z) (NaN for the others).
    fn element_rms(
        &self,
        lin: &Linearization,
        wen: &[Option<WenCoefficients>],
    ) -> Result<ElementRms> {
        let ne = self.tracked.len();
        let sys = self.system(lin, &self.dof_outputs())?;
        match self.spectra {
            InputSpectra::Grid { omega, psd } => {
                let h = self.element_transfer(&sys, omega, wen)?;
                let p = self.element_psd(&h, omega, psd);
                let mut sd = Vec::with_capacity(ne);
                let mut sv = Vec::with_capacity(ne);
                let mut zs = Vec::with_capacity(ne);
                let w2: Vec<f64> = omega.iter().map(|w| w * w).collect();
                for e in 0..ne {
                    let col: Vec<f64> = (0..omega.len()).map(|f| p[f * ne + e]).collect();
                    let colv: Vec<f64> = col.iter().zip(&w2).map(|(a, b)| a * b).collect();
                    let (d, v) = (
                        trapezoid(omega, &col).max(0.0).sqrt(),
                        trapezoid(omega, &colv).max(0.0).sqrt(),
                    );
                    sd.push(d);
                    sv.push(v);
                    zs.push(match wen[e] {
                        Some(c) => {
                            // S_zz = |G|²·S_dd and E[ḋz] = ∫ Re(jω·G*)·S_dd = ∫ ω·Im G·S_dd.
                            let (mut zz, mut vz) = (Vec::new(), Vec::new());
                            for (f, &w) in omega.iter().enumerate() {
                                let g = hysteretic_gain(c, w);
                                zz.push(g.norm_sqr() * col[f]);
                                vz.push(w * g.im * col[f]);
                            }
                            let sz = trapezoid(omega, &zz).max(0.0).sqrt();
                            let cov = trapezoid(omega, &vz);
                            let rho = if sz > 0.0 && v > 0.0 {
                                (cov / (sz * v)).clamp(-1.0, 1.0)
                            } else {
                                0.0
                            };
                            (sz, rho)
                        }
                        None => (f64::NAN, f64::NAN),
                    });
                }
                Ok((sd, sv, p, zs))
            }
            InputSpectra::Filter(filter) => {
                let (sd, sv) = self.covariance_rms(&sys, filter)?;
                Ok((sd, sv, Vec::new(), vec![(f64::NAN, f64::NAN); ne]))
            }
        }
    }

    /// Element RMS values from the covariance of the augmented state \[q, q̇, z\]: the model
    /// driven by u = c·z, dz/dt = V·A z + √V·b w̃ (one input, at one position).
    fn covariance_rms(
        &self,
        sys: &ForcedSystem,
        filter: &ShapingFilter,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = self.model.n();
        let m = filter.b.len();
        if m == 0 || filter.a.len() != m * m || filter.c.len() != m {
            return Err(CoreError::InvalidArgument(format!(
                "shaping filter: A must be m×m, b and c of length m (got {} entries of A, {} of \
                 b, {} of c)",
                filter.a.len(),
                m,
                filter.c.len()
            )));
        }
        let pts = sys.input_points(0);
        if pts.iter().any(|p| (p.0 - pts[0].0).abs() > 1e-12) {
            return Err(CoreError::InvalidArgument(
                "the covariance computation needs the input at one position (the wheelset \
                 delays are not finite-dimensional); give the spectrum on a frequency grid"
                    .into(),
            ));
        }
        let (mass, damping, stiffness) = sys.matrices();
        let mut g = vec![0.0; n];
        let mut gr = vec![0.0; n];
        for (_, pg, pr) in &pts {
            for i in 0..n {
                g[i] += pg[i];
                gr[i] += pr[i];
            }
        }
        use nalgebra::{DMatrix, DVector, RowDVector};
        let chol = DMatrix::from_row_slice(n, n, mass)
            .cholesky()
            .ok_or_else(|| {
                CoreError::InvalidModel("the mass matrix is not positive definite".into())
            })?;
        let minv = |x: &[f64], cols: usize| chol.solve(&DMatrix::from_row_slice(n, cols, x));
        let (mk, mc, mg, mgr) = (
            minv(stiffness, n),
            minv(damping, n),
            minv(&g, 1),
            minv(&gr, 1),
        );
        let v = self.speed;
        let fa = DMatrix::from_row_slice(m, m, &filter.a) * v;
        let fb = DVector::from_column_slice(&filter.b) * v.sqrt();
        let fc = RowDVector::from_row_slice(&filter.c);
        // u = c z; u̇ = c V A z + c √V b w̃.
        let ud_z = &fc * &fa;
        let ud_w = (&fc * &fb)[(0, 0)];
        let s = 2 * n + m;
        let mut f = DMatrix::<f64>::zeros(s, s);
        let mut l = DVector::<f64>::zeros(s);
        for i in 0..n {
            f[(i, n + i)] = 1.0;
            for j in 0..n {
                f[(n + i, j)] = -mk[(i, j)];
                f[(n + i, n + j)] = -mc[(i, j)];
            }
            for k in 0..m {
                f[(n + i, 2 * n + k)] = mg[(i, 0)] * fc[k] + mgr[(i, 0)] * ud_z[k];
            }
            l[n + i] = mgr[(i, 0)] * ud_w;
        }
        for i in 0..m {
            for j in 0..m {
                f[(2 * n + i, 2 * n + j)] = fa[(i, j)];
            }
            l[2 * n + i] = fb[i];
        }
        let p = lyapunov(&f, &(&l * l.transpose()))?;
        let mut sd = Vec::with_capacity(self.tracked.len());
        let mut sv = Vec::with_capacity(self.tracked.len());
        for t in &self.tracked {
            let rel = if t.relative.is_empty() { 0.0 } else { 1.0 };
            let mut a = RowDVector::<f64>::zeros(s);
            let mut b = RowDVector::<f64>::zeros(s);
            for &(i, c) in &t.row {
                a[i] += c;
                b[n + i] += c;
            }
            for k in 0..m {
                a[2 * n + k] -= rel * fc[k];
                b[2 * n + k] -= rel * ud_z[k];
            }
            // The rate's white-noise part: the displacement rate J q̇ has none (the input acts
            // through forces), the input rate has rel·c·√V·b.
            let through = (b.dot(&l.transpose()) - rel * ud_w).abs();
            sd.push((&a * &p * a.transpose())[(0, 0)].max(0.0).sqrt());
            if rel != 0.0 && ud_w.abs() > 1e-12 * (1.0 + through) {
                sv.push(f64::INFINITY);
            } else {
                sv.push((&b * &p * b.transpose())[(0, 0)].max(0.0).sqrt());
            }
        }
        Ok((sd, sv))
    }

    fn gains(
        &self,
        lin: &Linearization,
        wen: &[Option<WenCoefficients>],
        sz: &[f64],
        rho: &[f64],
    ) -> Result<Vec<Vec<(&'static str, f64)>>> {
        let mut out = Vec::with_capacity(self.tracked.len());
        for (e, t) in self.tracked.iter().enumerate() {
            if let (Some(h), Some(c)) = (&t.hysteretic, wen[e]) {
                out.push(vec![
                    ("stick_stiffness", h.stiffness),
                    ("yield_deflection", h.yield_deflection),
                    ("exponent", h.exponent),
                    ("rate_coefficient", c.rate),
                    ("decay_rate", c.hysteretic),
                    ("hysteretic_rms", sz[e]),
                    ("correlation", rho[e]),
                ]);
                continue;
            }
            let i = t.index;
            let op = lin.elements.get(&t.name).copied().unwrap_or_default();
            let amp = op.amplitude.unwrap_or(lin.amplitude);
            let freq = op.frequency.unwrap_or(lin.frequency);
            out.push(equivalent_quantities(
                &t.name,
                &self.model.elements[i],
                Excitation::Gaussian,
                amp,
                freq,
                lin,
            )?);
        }
        Ok(out)
    }

    fn stopped(&self, it: usize, why: impl std::fmt::Display) -> CoreError {
        CoreError::Stopped(format!(
            "statistical linearisation at speed {:.4} m/s, iteration {it}: {why}",
            self.speed
        ))
    }

    fn run(&mut self, cancel: Option<&CancelToken>) -> Result<StatLinResult> {
        let ne = self.tracked.len();
        let base = &self.opts.base;
        let mut sd: Vec<f64> = Vec::with_capacity(ne);
        let mut sv: Vec<f64> = Vec::with_capacity(ne);
        for t in &self.tracked {
            let op = base.elements.get(&t.name).copied().unwrap_or_default();
            let d = op.amplitude.unwrap_or(base.amplitude);
            let w = op.frequency.unwrap_or(base.frequency);
            if !(d.is_finite() && d > 0.0 && w.is_finite() && w > 0.0) {
                return Err(CoreError::InvalidModel(format!(
                    "statistical linearisation: starting RMS {d} and frequency {w} of {} must \
                     be finite and > 0",
                    t.name
                )));
            }
            sd.push(d);
            sv.push(d * w);
        }
        // Hysteretic coordinates start stuck-like: σ_z = min(σ_d, δ_y/2), uncorrelated with ḋ.
        let mut sz: Vec<f64> = self
            .tracked
            .iter()
            .zip(&sd)
            .map(|(t, d)| {
                t.hysteretic
                    .map_or(f64::NAN, |h| d.min(0.5 * h.yield_deflection))
            })
            .collect();
        let mut rho: Vec<f64> = self
            .tracked
            .iter()
            .map(|t| {
                if t.hysteretic.is_some() {
                    0.0
                } else {
                    f64::NAN
                }
            })
            .collect();
        let hysteretic = self.tracked.iter().any(|t| t.hysteretic.is_some());
        let mut wen = self.wen(&sv, &sz, &rho)?;
        let mut back: Option<(State, State)> = None;
        let mut history = Vec::new();
        let mut relax = self.opts.relaxation;
        let mut error = None;
        let mut converged = false;
        let mut it = 0;
        let mut lin = self.linearization(&sd, &sv)?;
        let mut elem_psd = Vec::new();
        let mut response = (vec![f64::NAN; ne], vec![f64::NAN; ne]);
        while it < self.opts.max_iterations {
            if should_stop(cancel) {
                error = Some(CoreError::Cancelled { completed: it });
                break;
            }
            it += 1;
            lin = self.linearization(&sd, &sv)?;
            wen = self.wen(&sv, &sz, &rho)?;
            let (lam, neutral) = if hysteretic {
                self.rightmost_hysteretic(&lin, &wen)?
            } else {
                (self.rightmost(&lin)?, 0.0)
            };
            if lam.re >= neutral && relax > 1.0 / 64.0 {
                // The hysteretic closure: an unstable iterate (an overshoot of σ_z, which makes
                // C_e < 0) is retried closer to the previous one, the relaxation halved.
                if let Some((from, to)) = &back {
                    relax *= 0.5;
                    (sd, sv, sz, rho) = relaxed(from, to, relax);
                    history.push(f64::NAN);
                    continue;
                }
            }
            if lam.re >= neutral {
                error = Some(self.stopped(
                    it,
                    format!(
                        "the equivalent linear system is unstable (eigenvalue {:.4e} {:+.4e}i \
                         1/s): no stationary random response at these RMS values (above the \
                         critical speed of the equivalent system?); element RMS so far: {}",
                        lam.re,
                        lam.im,
                        self.describe(&sd)
                    ),
                ));
                break;
            }
            let (mut nd, mut nv, p, zs) = self.element_rms(&lin, &wen)?;
            elem_psd = p;
            response = (nd.clone(), nv.clone());
            let (mut nz, mut nrho): (Vec<f64>, Vec<f64>) = zs.into_iter().unzip();
            // Held elements keep their values (their response is reported, not used).
            for (e, t) in self.tracked.iter().enumerate() {
                if t.held {
                    nd[e] = sd[e];
                    nv[e] = sv[e];
                    nz[e] = sz[e];
                    nrho[e] = rho[e];
                }
            }
            let rel = |a: f64, b: f64| {
                if a.is_infinite() && b.is_infinite() {
                    0.0
                } else {
                    (a - b).abs() / b.abs().max(RMS_FLOOR)
                }
            };
            let change = sd
                .iter()
                .zip(&nd)
                .map(|(a, b)| rel(*a, *b))
                .chain(sv.iter().zip(&nv).map(|(a, b)| rel(*a, *b)))
                .chain(
                    sz.iter()
                        .zip(&nz)
                        .filter(|(a, _)| !a.is_nan())
                        .map(|(a, b)| rel(*a, *b)),
                )
                .chain(
                    rho.iter()
                        .zip(&nrho)
                        .filter(|(a, _)| !a.is_nan())
                        .map(|(a, b)| (a - b).abs()),
                )
                .fold(0.0f64, f64::max);
            if let Some(&prev) = history.last() {
                if change >= prev {
                    relax = (relax * 0.5).max(1.0 / 64.0);
                }
            }
            history.push(change);
            if change < self.opts.tolerance || ne == 0 {
                sd = nd;
                sv = nv;
                sz = nz;
                rho = nrho;
                converged = true;
                break;
            }
            let from = (sd, sv, sz, rho);
            let to = (nd, nv, nz, nrho);
            (sd, sv, sz, rho) = relaxed(&from, &to, relax);
            if hysteretic {
                back = Some((from, to));
            }
        }
        if converged {
            if let Some((t, d)) = self.tracked.iter().zip(&sd).find(|(t, d)| **d > t.max_rms) {
                converged = false;
                error = Some(self.stopped(
                    it,
                    format!(
                        "the RMS lateral displacement of {} relative to the track, {d:.4e} m, \
                         exceeds a quarter of its geometry table's range ({:.4e} m): the \
                         Gaussian describing function needs ±4σ inside the table (frequent \
                         flange contact at this speed and track)",
                        t.name,
                        4.0 * t.max_rms
                    ),
                ));
            }
        }
        if !converged && error.is_none() {
            error = Some(self.stopped(
                it,
                format!(
                    "the RMS values did not become consistent in {} iterations (last relative \
                     change {:.3e}, tolerance {:.1e}); element RMS: {}",
                    self.opts.max_iterations,
                    history.last().copied().unwrap_or(f64::NAN),
                    self.opts.tolerance,
                    self.describe(&sd)
                ),
            ));
        }
        // The outputs of the last equivalent system solved.
        let mut outputs = self.dof_outputs();
        outputs.extend(
            self.model
                .element_names
                .iter()
                .map(|e| Output::Force { element: e.clone() }),
        );
        let sys = self.system(&lin, &outputs)?;
        let (omega, psd, rms, names, units) = match self.spectra {
            InputSpectra::Grid { omega, psd } => {
                let mut t = self.transfer(&sys, omega, &wen)?;
                self.hysteretic_forces(&mut t, &wen);
                let y = output_psd(&t, psd)?;
                let no = t.outputs.len();
                let rms = (0..no)
                    .map(|o| {
                        let col: Vec<f64> = (0..omega.len()).map(|f| y[f * no + o]).collect();
                        trapezoid(omega, &col).max(0.0).sqrt()
                    })
                    .collect();
                (omega.clone(), y, rms, t.outputs, t.units)
            }
            InputSpectra::Filter(filter) => {
                let var = sys.covariance_variances(filter)?;
                let t = sys.transfer(&[1.0])?;
                (
                    Vec::new(),
                    Vec::new(),
                    var.into_iter().map(|v| v.max(0.0).sqrt()).collect(),
                    t.outputs,
                    t.units,
                )
            }
        };
        let gains = self.gains(&lin, &wen, &sz, &rho)?;
        Ok(StatLinResult {
            speed: self.speed,
            elements: self.tracked.iter().map(|t| t.name.clone()).collect(),
            element_rms: sd,
            element_rate_rms: sv,
            element_response_rms: response.0,
            element_response_rate_rms: response.1,
            gains,
            outputs: names,
            units,
            rms,
            omega,
            psd,
            element_psd: elem_psd,
            iterations: it,
            history,
            converged,
            linearization: lin,
            error,
        })
    }

    /// The force outputs of the hysteretic elements in `t` (DOFs first, then every element's
    /// force in model order): k_s·z = k_s·C_e·jω/(jω − K_e)·(J_e H) (their linear force rows
    /// are zero).
    fn hysteretic_forces(&self, t: &mut Transfer, wen: &[Option<WenCoefficients>]) {
        let (n, ni, no) = (self.model.n(), self.inputs.len(), t.outputs.len());
        for (tr, c) in self.tracked.iter().zip(wen) {
            let (Some(h), Some(c)) = (&tr.hysteretic, c) else {
                continue;
            };
            let o = n + tr.index;
            for (f, &w) in t.omega.iter().enumerate() {
                let k = h.complex_stiffness(*c, w);
                for j in 0..ni {
                    let d = tr.row.iter().fold(C64::new(0.0, 0.0), |a, &(i, ci)| {
                        a + t.values[(f * no + i) * ni + j] * ci
                    });
                    t.values[(f * no + o) * ni + j] = k * d;
                }
            }
        }
    }

    fn describe(&self, sd: &[f64]) -> String {
        let mut s: Vec<String> = self
            .tracked
            .iter()
            .zip(sd)
            .take(6)
            .map(|(t, v)| format!("{} {v:.4e}", t.name))
            .collect();
        if self.tracked.len() > 6 {
            s.push(format!("… ({} elements)", self.tracked.len()));
        }
        if s.is_empty() {
            "none (no nonlinear element)".into()
        } else {
            s.join(", ")
        }
    }
}

/// The statistical-linearisation random response of `model` at forward speed `speed` \[m/s\] to
/// the track inputs `inputs` with spectra `spectra` (see the module documentation).
/// Interruptible through `cancel` or the thread's ambient token.
///
/// # Errors
/// `InvalidInput`/`InvalidArgument` for bad options, spectra or inputs; the linearisation's and
/// the forced response's errors. Non-convergence, an unstable equivalent system and a
/// cancellation are not errors here: the result comes back with `converged = false`, the last
/// iterate and the reason in [`StatLinResult::error`].
pub fn statistical_linearization(
    model: &CompiledModel,
    speed: f64,
    inputs: &[TrackInput],
    spectra: &InputSpectra,
    options: &StatLinOptions,
    cancel: Option<&CancelToken>,
) -> Result<StatLinResult> {
    let mut s = Solver::new(model, speed, inputs, spectra, options)?;
    s.run(cancel)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use std::f64::consts::PI;

    /// A mass on a track spring (a profile contact), a damper and a Coulomb slider to ground.
    fn oscillator(friction: f64) -> CompiledModel {
        let text = format!(
            r#"
name = "friction oscillator"
[[bodies]]
name = "m"
dofs = [{{ kind = "vertical", inertia = 1000.0 }}]
[[elements]]
type = "spring"
name = "k"
deflection = {{ "m.vertical" = 1.0 }}
stiffness = 4.0e5
[[elements]]
type = "damper"
name = "c"
deflection = {{ "m.vertical" = 1.0 }}
damping = 2.0e3
[[elements]]
type = "coulomb_friction"
name = "f"
deflection = {{ "m.vertical" = 1.0 }}
break_out = {friction}
"#
        );
        Model::from_toml(&text).unwrap().compile().unwrap()
    }

    fn contact() -> Vec<ProfileContact> {
        vec![ProfileContact {
            element: "k".into(),
            position: 0.0,
        }]
    }

    /// First-order filter of spatial corner α \[rad/m\] and RMS σ \[m\].
    fn filter(alpha: f64, sigma: f64) -> ShapingFilter {
        ShapingFilter {
            a: vec![-alpha],
            b: vec![1.0],
            c: vec![sigma * (2.0 * alpha).sqrt()],
        }
    }

    /// Velocity variance of m ẍ + c ẋ + k x = k z, ż = −a z + g w (unit white noise): the
    /// third-order table integral I₃ (James, Nichols & Phillips 1947) of
    /// s·k·g / ((s + a)(m s² + c s + k)).
    fn velocity_variance(m: f64, c: f64, k: f64, a: f64, g: f64) -> f64 {
        // A(s) = a3 s³ + a2 s² + a1 s + a0, B(s) = b1 s (times k g).
        let (a3, a2, a1, a0) = (m, c + a * m, k + a * c, a * k);
        let b1 = k * g;
        b1 * b1 * a0 * a3 / (2.0 * a0 * a3 * (a1 * a2 - a0 * a3))
    }

    #[test]
    fn coulomb_oscillator_matches_caughey_equivalent_damping() {
        let (m, c, k, fr) = (1000.0, 2.0e3, 4.0e5, 150.0);
        let (alpha, sigma, v) = (0.5, 2e-3, 20.0);
        let model = oscillator(fr);
        let spec = InputSpectra::Filter(filter(alpha, sigma));
        let opts = StatLinOptions {
            tolerance: 1e-12,
            profile: contact(),
            ..StatLinOptions::default()
        };
        let r = statistical_linearization(&model, v, &[TrackInput::Profile], &spec, &opts, None)
            .unwrap();
        assert!(r.converged, "{:?}", r.error);
        // The closed-form fixed point σ_v² = I₃(c + √(2/π)F/σ_v) by bisection.
        let g = sigma * (2.0 * alpha).sqrt() * v.sqrt();
        let resid =
            |s: f64| s * s - velocity_variance(m, c + (2.0 / PI).sqrt() * fr / s, k, v * alpha, g);
        let (mut lo, mut hi) = (1e-6, 10.0);
        assert!(resid(lo) < 0.0 && resid(hi) > 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if resid(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let want = 0.5 * (lo + hi);
        let got = r.element_rate_rms[0];
        assert!((got - want).abs() < 1e-8 * want, "{got} vs {want}");
        let (_, cd) = r.gains[0].iter().fold((0.0, 0.0), |acc, g| {
            if g.0 == "damping" {
                (acc.0, g.1)
            } else {
                acc
            }
        });
        assert!((cd - (2.0 / PI).sqrt() * fr / want).abs() < 1e-7 * cd);
    }

    /// `hold`: the slider kept at a given rate RMS σ_h; the response's rate RMS is then the
    /// closed form σ′² = I₃(c + √(2/π)F/σ_h), the map σ → σ′ whose fixed point the first test
    /// finds; at that fixed point σ′ = σ_h.
    #[test]
    fn held_element_returns_the_map() {
        let (m, c, k, fr) = (1000.0, 2.0e3, 4.0e5, 150.0);
        let (alpha, sigma, v): (f64, f64, f64) = (0.5, 2e-3, 20.0);
        let model = oscillator(fr);
        let g = sigma * (2.0 * alpha).sqrt() * v.sqrt();
        let image =
            |sh: f64| velocity_variance(m, c + (2.0 / PI).sqrt() * fr / sh, k, v * alpha, g).sqrt();
        for sh in [1e-3, 1e-2, 1e-1] {
            let mut base = Linearization::default();
            // Start (and stay) at rate RMS sh: displacement 1 mm, frequency sh / 1 mm.
            base.elements.insert(
                "f".into(),
                Operating {
                    amplitude: Some(1e-3),
                    frequency: Some(sh / 1e-3),
                },
            );
            let opts = StatLinOptions {
                tolerance: 1e-12,
                profile: contact(),
                hold: vec!["f".into()],
                base,
                ..StatLinOptions::default()
            };
            let r = statistical_linearization(
                &model,
                v,
                &[TrackInput::Profile],
                &InputSpectra::Filter(filter(alpha, sigma)),
                &opts,
                None,
            )
            .unwrap();
            assert!(r.converged && r.iterations == 1, "{:?}", r.error);
            assert!((r.element_rate_rms[0] - sh).abs() < 1e-12 * sh);
            let (got, want) = (r.element_response_rate_rms[0], image(sh));
            assert!(
                (got - want).abs() < 1e-8 * want,
                "σ_h {sh}: {got} vs {want}"
            );
        }
        // An unknown or linear element cannot be held.
        let opts = StatLinOptions {
            profile: contact(),
            hold: vec!["k".into()],
            ..StatLinOptions::default()
        };
        let err = statistical_linearization(
            &model,
            v,
            &[TrackInput::Profile],
            &InputSpectra::Filter(filter(alpha, sigma)),
            &opts,
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("hold") && err.contains("\"k\""), "{err}");
    }

    #[test]
    fn grid_and_covariance_agree_and_linear_is_one_step() {
        let model = oscillator(150.0);
        let (alpha, sigma, v) = (0.5, 2e-3, 20.0);
        let f = filter(alpha, sigma);
        let omega: Vec<f64> = (0..=40000).map(|i| 0.01 * i as f64).collect();
        let big: Vec<f64> = omega.iter().map(|w| w / v).collect();
        let psd: Vec<C64> = f
            .psd(&big)
            .unwrap()
            .into_iter()
            .map(|s| C64::new(s / v, 0.0))
            .collect();
        let opts = StatLinOptions {
            tolerance: 1e-10,
            profile: contact(),
            ..StatLinOptions::default()
        };
        let a = statistical_linearization(
            &model,
            v,
            &[TrackInput::Profile],
            &InputSpectra::Grid { omega, psd },
            &opts,
            None,
        )
        .unwrap();
        let b = statistical_linearization(
            &model,
            v,
            &[TrackInput::Profile],
            &InputSpectra::Filter(f),
            &opts,
            None,
        )
        .unwrap();
        assert!(a.converged && b.converged);
        let (x, y) = (a.element_rms[0], b.element_rms[0]);
        assert!((x - y).abs() < 1e-3 * y, "{x} vs {y}");
        // A linear model: no element to iterate, one system solved.
        let lin = Model::from_toml(crate::model::tests::WHEELSET)
            .unwrap()
            .compile()
            .unwrap();
        let r = statistical_linearization(
            &lin,
            20.0,
            &[TrackInput::Alignment],
            &InputSpectra::Filter(filter(0.3, 1e-3)),
            &StatLinOptions::default(),
            None,
        )
        .unwrap();
        assert!(r.converged && r.iterations == 1 && r.elements.is_empty());
    }
}
