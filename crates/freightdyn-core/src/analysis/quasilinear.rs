//! Limit cycles by harmonic balance: the report's quasi-linear analysis.
//!
//! Every nonlinear element is replaced by its sinusoidal describing function
//! ([`super::linear`]) at its *own* operating amplitude and at the frequency of the motion. A limit
//! cycle of amplitude A (of a reference coordinate r, by default the lateral coordinate of the
//! first wheel/rail element: the leading wheelset) at speed V and angular frequency ω is a point
//! where the quasi-linear state matrix has a pair λ = ±iω on the imaginary axis and the element
//! amplitudes are consistent with that pair's mode shape v (the configuration part):
//!
//! ```text
//!   Re λ(V; X, ω) = 0,    X_e = A · |J_e v| / |J_r v|,    ω = Im λ
//! ```
//!
//! with J_e the element's coordinate row (the lateral row of a wheel/rail element). A wheel/rail
//! element with a saturating creep law is tracked too: its creep forces are replaced by the
//! describing function of their saturation ([`crate::elements::wheel_rail::creep_df`]) under the
//! creepages of the mode — the complex amplitudes A·J v of its lateral, yaw and torsion rows at
//! the cycle's frequency and speed — and those amplitudes and the speed join the fixed point
//! (iterated to the same tolerance; at the first point of a branch the creep starts linear). At a given A
//! the equations are solved as a fixed point a = g(a) of a = (X, ω, creepages, their speed), each
//! evaluation of g solving the speed V at which the critical pair has zero real part, until the
//! amplitudes change by less than the tolerance: by substitution while it contracts fast, and by
//! Newton's method on F(a) = a − g(a) = 0 (forward-difference Jacobian, step limited to a quarter
//! of each unknown's scale and halved until ‖F‖∞ falls) once the substitution is seen to diverge
//! or contract slowly, falling back to the substitution (relaxed to ½ and ¼) when Newton fails. The speed solve follows the critical eigenpair by Newton's method on the bordered
//! eigen system ([`crate::linalg::eigenpair`]) from the previous evaluation's pair and Newton's
//! method on Re λ(V) with the exact ∂λ/∂V; a full eigen decomposition starts the branch, checks
//! each point's pair, and with bracketing and the Illinois variant of regula falsi on Re λ(V) is
//! the fall-back when the followed pair is lost or Newton leaves the speed range.
//!
//! **Continuation in amplitude.** The curve A ↦ V(A) is traced by natural continuation in A
//! (not a grid search over V): each new amplitude A + h starts from the secant extrapolation of
//! the last two points, and the step h grows after easy steps and halves after a failed or
//! too-large jump, down to a minimum step. Folds of the curve in speed (points A and B of the
//! report's Figure 2-4, where dV/dA = 0) are regular points of this parametrisation. Where it
//! finds no cycle at the smallest step (a fold in amplitude, or the speed solve at fixed element
//! amplitudes having no root although the coupled system has one, as where V(A) is nearly
//! vertical), the branch goes on by pseudo-arclength steps in the scaled (A, V) plane: A and V
//! both unknowns beside the fixed point's, the speed solve replaced by the equation Re λ = 0, and
//! the step normal to the secant; the whole system solved by Newton's method as above. The points
//! are then in order along the branch (A need not increase), and it ends at `amplitude_max`, or
//! with an error and the points found so far kept where the next step would leave the speed range
//! or at the smallest arclength step.
//!
//! **Stability.** A cycle is stable when a small growth of its amplitude at fixed speed makes the
//! critical pair damped, i.e. ∂Re λ/∂A < 0 at fixed V (the amplitude decays back); this is
//! evaluated by a central difference in A with the mode shape, frequency and speed frozen. Where
//! the pair crosses the axis with ∂Re λ/∂V > 0 this is the familiar rule "stable where V(A)
//! rises".
//!
//! **Points A and B.** A is the lowest speed of any point of the branch (the lowest speed at which
//! hunting can be sustained), located at an interior minimum by a parabola through the three
//! neighbouring points; B the highest speed of a stable point (an interior maximum likewise, else
//! the branch end, marked as such).

use super::linear::{Excitation, LinearModel, Linearization, Linearizer};
use super::modal::{ModalWork, C64};
use crate::cancel::CancelToken;
use crate::error::{CoreError, Result};
use crate::linalg::eigenpair::PairWork;
use crate::model::compile::{CompiledModel, Resolved, Sparse};

/// Options of the quasi-linear limit-cycle analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiLinearOptions {
    /// The reference coordinate whose amplitude is A: a DOF name, or an element name (a
    /// wheel/rail element's lateral coordinate, a one-coordinate element's deflection); `None`
    /// for the lateral coordinate of the first wheel/rail element (the leading wheelset).
    pub reference: Option<String>,
    /// First amplitude of the branch \[m\] (or \[rad\]).
    pub amplitude_min: f64,
    /// Last amplitude of the branch \[m\].
    pub amplitude_max: f64,
    /// Initial amplitude step \[m\]; it adapts between `amplitude_step / 64` and
    /// `2 · amplitude_step`.
    pub amplitude_step: f64,
    /// Speed range searched for the crossing \[m/s\].
    pub speed_min: f64,
    /// Upper end of the speed range \[m/s\].
    pub speed_max: f64,
    /// Initial speed guess for the first point \[m/s\]; `None` for the linear critical speed at
    /// the first amplitude (scanned in the range).
    pub speed_guess: Option<f64>,
    /// Relative tolerance of the element amplitudes and the frequency (fixed point) \[-\].
    pub tolerance: f64,
    /// Speed tolerance \[m/s\].
    pub speed_tolerance: f64,
    /// Iteration limit of the fixed point and of the speed solve.
    pub max_iterations: usize,
    /// Largest number of branch points.
    pub max_points: usize,
    /// Overrides and operating points of elements that the mode shape does not set (the
    /// excitation is always sinusoidal here).
    pub base: Linearization,
}

impl Default for QuasiLinearOptions {
    fn default() -> Self {
        QuasiLinearOptions {
            reference: None,
            amplitude_min: 1e-4,
            amplitude_max: 0.02,
            amplitude_step: 2.5e-4,
            speed_min: 1.0,
            speed_max: 100.0,
            speed_guess: None,
            tolerance: 1e-8,
            speed_tolerance: 1e-7,
            max_iterations: 200,
            max_points: 2000,
            base: Linearization::default(),
        }
    }
}

/// One limit cycle of the quasi-linear system.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiLinearPoint {
    /// Amplitude A of the reference coordinate \[m\] (or \[rad\]).
    pub amplitude: f64,
    /// Forward speed V \[m/s\].
    pub speed: f64,
    /// Angular frequency ω of the cycle \[rad/s\].
    pub frequency: f64,
    /// ∂Re λ/∂A at fixed speed \[1/(s·m)\]: negative for a stable cycle.
    pub growth_slope: f64,
    /// Whether the cycle is stable (`growth_slope < 0`).
    pub stable: bool,
    /// Operating amplitude of each nonlinear element, in [`QuasiLinearBranch::elements`] order
    /// \[m\] or \[rad\].
    pub element_amplitudes: Vec<f64>,
    /// Evaluations of the fixed-point map this point took (substitution steps, and with
    /// Newton's method each Jacobian column and line-search trial).
    pub iterations: usize,
    /// Configuration part of the critical mode shape, scaled so that the reference coordinate's
    /// entry is 1 (multiply by A for the cycle's complex amplitudes) \[-\].
    pub mode_shape: Vec<C64>,
}

/// A point of the branch where the speed is extreme (Figure 2-4's A or B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    /// Speed \[m/s\].
    pub speed: f64,
    /// Amplitude \[m\].
    pub amplitude: f64,
    /// True at an interior extremum of V(A) (a fold of the branch in speed); false when it is an
    /// end of the branch.
    pub fold: bool,
}

/// The traced A–V curve.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiLinearBranch {
    /// Name of the reference coordinate.
    pub reference: String,
    /// Names of the nonlinear elements whose amplitudes follow the mode shape.
    pub elements: Vec<String>,
    /// Points in order along the branch: increasing amplitude, except past a fold in amplitude
    /// (the pseudo-arclength part, see the module documentation).
    pub points: Vec<QuasiLinearPoint>,
    /// Point A: lowest speed at which a limit cycle exists.
    pub point_a: Option<BranchPoint>,
    /// Point B: highest speed of a stable limit cycle.
    pub point_b: Option<BranchPoint>,
    /// Why the branch stopped before `amplitude_max`, if it did (the points up to there are
    /// kept).
    pub error: Option<CoreError>,
}

/// A nonlinear element whose amplitude follows the mode shape.
struct Tracked {
    name: String,
    /// Index of the element in the compiled model.
    index: usize,
    row: Sparse,
    /// A wheel/rail element with a saturating creep law: its (lateral, yaw, torsion) rows, whose
    /// complex amplitudes in the mode shape drive the describing function of creep saturation.
    creep_rows: Option<[Option<Sparse>; 3]>,
}

fn row_amplitude(row: &Sparse, v: &[C64]) -> f64 {
    row.iter()
        .fold(C64::new(0.0, 0.0), |s, &(i, c)| s + v[i] * c)
        .norm()
}

/// Whether the caller (explicit token or the thread's ambient one) asks to stop.
pub(crate) fn should_stop(cancel: Option<&CancelToken>) -> bool {
    cancel.is_some_and(CancelToken::is_cancelled) || crate::cancel::cancelled()
}

fn stopped(what: &str, amplitude: f64, speed: f64, why: impl std::fmt::Display) -> CoreError {
    CoreError::Stopped(format!(
        "{what} at amplitude {amplitude:.6e} m, speed {speed:.4} m/s: {why}"
    ))
}

/// The critical pair at one evaluation: eigenvalue (Im > 0) and the configuration part of its
/// mode shape scaled to |J_r v| = 1.
struct Critical {
    lambda: C64,
    shape: Vec<C64>,
}

/// The critical pair followed by Newton's method: eigenvalue and full state eigenvector
/// (length 2n) normalised to J_r q = 1.
#[derive(Debug, Clone)]
struct Pair {
    lambda: C64,
    vector: Vec<C64>,
}

/// Newton steps of one eigenpair refinement before it counts as failed.
const PAIR_ITERATIONS: usize = 12;
/// Newton steps of the speed solve on the followed pair before falling back to bracketing.
const SPEED_ITERATIONS: usize = 40;
/// Substitution iterations of a point's fixed point before it may switch to Newton's method.
const NEWTON_AFTER: usize = 4;
/// Factor by which the change of one substitution step must exceed the previous one for the
/// substitution to count as diverging.
const DIVERGING: f64 = 2.0;
/// Number of changes over which the substitution's contraction rate is estimated.
const RATE_WINDOW: usize = 3;
/// Newton's method is worth it when the substitution needs more than this many iterations per
/// unknown of the fixed point (a Newton step costs one evaluation per unknown and one more).
const NEWTON_WORTH: f64 = 2.0;
/// Iteration after which the substitution is relaxed to ½ (and Newton's method is tried if it
/// was not).
const RELAX_AFTER: usize = 30;
/// Newton steps on the fixed point per attempt.
const NEWTON_ITERATIONS: usize = 12;
/// Relative forward-difference step of the fixed point's Jacobian \[-\].
const NEWTON_STEP: f64 = 1e-6;
/// Largest Newton step on any unknown, relative to its scale \[-\].
const NEWTON_TRUST: f64 = 0.25;
/// Step halvings of a Newton step before the attempt fails.
const NEWTON_HALVINGS: usize = 8;

/// The fixed-point map g at one iterate (see `Solver::map`).
struct MapValue {
    /// The quasi-linear model at the iterate.
    lin: LinearModel,
    /// Speed with the critical pair on the imaginary axis \[m/s\].
    speed: f64,
    /// That pair.
    critical: Critical,
    /// Element amplitudes of its mode shape \[m\] or \[rad\].
    x: Vec<f64>,
    /// Its frequency \[rad/s\].
    w: f64,
    /// Creepage amplitudes of the saturating elements in its mode shape \[m, rad\].
    motion: Vec<Option<[C64; 3]>>,
}

/// The line of one pseudo-arclength step in the (amplitude, speed) plane.
struct Arc {
    /// Predicted (A \[m\], V \[m/s\]).
    predicted: [f64; 2],
    /// Unit tangent in the scaled plane (A/s_A, V/s_V) \[-\].
    tangent: [f64; 2],
    /// Scales (s_A \[m\], s_V \[m/s\]).
    scale: [f64; 2],
}

/// An iterate of a point's fixed point and where its map evaluation started.
struct Best {
    change: f64,
    x: Vec<f64>,
    w: f64,
    motion: Vec<Option<[C64; 3]>>,
    motion_speed: f64,
    pair: Option<Pair>,
    v: f64,
    near: Option<C64>,
}

/// The solver state shared by the points of one branch.
struct Solver<'a> {
    model: &'a CompiledModel,
    opts: &'a QuasiLinearOptions,
    reference_name: String,
    reference: Sparse,
    tracked: Vec<Tracked>,
    work: ModalWork,
    pair_work: PairWork,
    /// The critical pair of the last evaluation, when it is being followed.
    pair: Option<Pair>,
    /// The critical pair of the last accepted branch point (the start of the next point).
    accepted: Option<Pair>,
    /// Follow the pair by Newton's method (false: every evaluation by a full eigen
    /// decomposition, the reference the tests compare with).
    follow: bool,
    a: Vec<f64>,
    apv: Vec<C64>,
    vals: Vec<C64>,
    vecs: Vec<C64>,
    res: Vec<f64>,
    /// The model prepared for the repeated linearisations (made at the first one).
    linearizer: Option<Linearizer<'a>>,
    /// (element index, amplitude, frequency) of the tracked elements, for the linearizer.
    operating: Vec<(usize, f64, f64)>,
    /// Per tracked element with creep saturation: the complex amplitudes of its (y, ψ, ϑ) in the
    /// current iterate \[m, rad\] (`None`: linear creep), and the speed of their describing
    /// function \[m/s\].
    motion: Vec<Option<[C64; 3]>>,
    motion_speed: f64,
    /// The mode shape of the last accepted branch point (the creepages' start at the next).
    accepted_shape: Option<Vec<C64>>,
    /// Newton steps of the last pseudo-arclength point.
    arc_steps: usize,
}

/// The reference coordinate and the nonlinear elements of a model: (name, row), tracked.
fn reference_and_tracked(
    model: &CompiledModel,
    reference: Option<&str>,
) -> Result<((String, Sparse), Vec<Tracked>)> {
    let mut tracked = Vec::new();
    let mut first_lateral = None;
    let mut named = None;
    for (index, (name, e)) in model.element_names.iter().zip(&model.elements).enumerate() {
        let (row, linear, creep_rows) = match e {
            Resolved::Scalar { coordinate, law } => (coordinate, law.is_linear(), None),
            Resolved::WheelRail {
                lateral,
                yaw,
                torsion,
                element,
                ..
            } => {
                first_lateral.get_or_insert_with(|| (name.clone(), lateral.clone()));
                // Creep saturation is a nonlinearity of the element too: its describing function
                // follows the mode's creepages.
                let saturates = element.creep_law.saturates();
                let rows =
                    saturates.then(|| [Some(lateral.clone()), Some(yaw.clone()), torsion.clone()]);
                (lateral, element.is_linear() && !saturates, rows)
            }
        };
        if reference == Some(name.as_str()) {
            named = Some((name.clone(), row.clone()));
        }
        if !linear {
            tracked.push(Tracked {
                name: name.clone(),
                index,
                row: row.clone(),
                creep_rows,
            });
        }
    }
    let reference = match reference {
        None => first_lateral.ok_or_else(|| {
            CoreError::InvalidArgument(
                "reference = None, but the model has no wheel/rail element: name the reference \
                 coordinate (a DOF or an element)"
                    .into(),
            )
        })?,
        Some(r) => match named {
            Some(found) => found,
            None => match model.dof_names.iter().position(|d| d == r) {
                Some(i) => (r.to_string(), vec![(i, 1.0)]),
                None => {
                    return Err(CoreError::InvalidArgument(format!(
                        "reference = {r:?} is neither a DOF nor an element of the model; DOFs: {}",
                        model.dof_names.join(", ")
                    )))
                }
            },
        },
    };
    Ok((reference, tracked))
}

/// The reference coordinate of a model as a row over its DOFs, with its name (see
/// [`QuasiLinearOptions::reference`]).
pub fn reference_row(model: &CompiledModel, reference: Option<&str>) -> Result<(String, Sparse)> {
    Ok(reference_and_tracked(model, reference)?.0)
}

fn check_options(o: &QuasiLinearOptions) -> Result<()> {
    let positive = |name: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(CoreError::InvalidInput {
                name,
                value: v,
                reason: "must be finite and > 0",
            })
        }
    };
    positive("amplitude_min", o.amplitude_min)?;
    positive("amplitude_max", o.amplitude_max)?;
    positive("amplitude_step", o.amplitude_step)?;
    positive("speed_min", o.speed_min)?;
    positive("speed_max", o.speed_max)?;
    positive("tolerance", o.tolerance)?;
    positive("speed_tolerance", o.speed_tolerance)?;
    if o.amplitude_max <= o.amplitude_min {
        return Err(CoreError::InvalidInput {
            name: "amplitude_max",
            value: o.amplitude_max,
            reason: "must exceed amplitude_min [m]",
        });
    }
    if o.speed_max <= o.speed_min {
        return Err(CoreError::InvalidInput {
            name: "speed_max",
            value: o.speed_max,
            reason: "must exceed speed_min [m/s]",
        });
    }
    if let Some(g) = o.speed_guess {
        if !(g.is_finite() && g >= o.speed_min && g <= o.speed_max) {
            return Err(CoreError::InvalidInput {
                name: "speed_guess",
                value: g,
                reason: "must lie in [speed_min, speed_max] [m/s]",
            });
        }
    }
    if o.max_iterations == 0 || o.max_points < 2 {
        return Err(CoreError::InvalidInput {
            name: "max_iterations",
            value: o.max_iterations as f64,
            reason: "max_iterations must be > 0 and max_points >= 2",
        });
    }
    Ok(())
}

impl<'a> Solver<'a> {
    fn new(model: &'a CompiledModel, opts: &'a QuasiLinearOptions) -> Result<Self> {
        check_options(opts)?;
        let ((reference_name, reference), tracked) =
            reference_and_tracked(model, opts.reference.as_deref())?;
        let tracked_len = tracked.len();
        Ok(Solver {
            model,
            opts,
            reference_name,
            reference,
            tracked,
            work: ModalWork::new(2 * model.n()),
            pair_work: PairWork::default(),
            pair: None,
            accepted: None,
            follow: true,
            a: Vec::new(),
            apv: Vec::new(),
            vals: Vec::new(),
            vecs: Vec::new(),
            res: Vec::new(),
            linearizer: None,
            operating: Vec::new(),
            motion: vec![None; tracked_len],
            motion_speed: f64::NAN,
            accepted_shape: None,
            arc_steps: 0,
        })
    }

    /// The complex amplitudes of the creep-saturating elements' (y, ψ, ϑ) in the mode `shape`
    /// (reference entry 1) at reference amplitude `amp` \[m\].
    fn motion_of(&self, shape: &[C64], amp: f64) -> Vec<Option<[C64; 3]>> {
        let z = |row: &Option<Sparse>| {
            row.as_ref().map_or(C64::new(0.0, 0.0), |r| {
                r.iter()
                    .fold(C64::new(0.0, 0.0), |s, &(i, c)| s + shape[i] * c)
                    * amp
            })
        };
        self.tracked
            .iter()
            .map(|t| {
                t.creep_rows
                    .as_ref()
                    .map(|r| [z(&r[0]), z(&r[1]), z(&r[2])])
            })
            .collect()
    }

    /// Relative change from the current motion to `new` (largest over the elements of the
    /// largest entry change over the largest entry) \[-\].
    fn motion_change(&self, new: &[Option<[C64; 3]>]) -> f64 {
        self.motion
            .iter()
            .zip(new)
            .map(|(a, b)| match (a, b) {
                (Some(a), Some(b)) => {
                    let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max).max(1e-300);
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| (x - y).norm())
                        .fold(0.0, f64::max)
                        / scale
                }
                (None, Some(_)) => f64::INFINITY,
                _ => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// The linear model with element amplitudes `x` at frequency `w`: the base linearisation
    /// (sinusoidal) with the tracked elements at (x, w) and the others' default frequency w.
    fn linearise(&mut self, x: &[f64], w: f64) -> Result<LinearModel> {
        if self.linearizer.is_none() {
            let mut lin: Linearization = self.opts.base.clone();
            lin.excitation = Excitation::Sinusoidal;
            self.linearizer = Some(Linearizer::new(self.model, &lin)?);
        }
        self.operating.clear();
        self.operating
            .extend(self.tracked.iter().zip(x).map(|(t, &xe)| (t.index, xe, w)));
        match self.linearizer.as_mut() {
            Some(l) => {
                for (t, m) in self.tracked.iter().zip(&self.motion) {
                    if t.creep_rows.is_some() {
                        l.set_creep_motion(t.index, m.map(|z| (z, self.motion_speed)))?;
                    }
                }
                l.linearise(w, &self.operating)
            }
            None => unreachable!("made above"),
        }
    }

    /// The critical pair of the quasi-linear system (element amplitudes `x`, frequency `w`) at
    /// speed `v`: the oscillatory eigenvalue nearest `near` (or the rightmost oscillatory one).
    fn critical(
        &mut self,
        lin: &super::linear::LinearModel,
        v: f64,
        near: Option<C64>,
        shape: bool,
    ) -> Result<Critical> {
        let n = lin.n();
        let m = 2 * n;
        lin.state_matrix_into(v, &mut self.a)?;
        self.vals.clear();
        self.vecs.clear();
        self.res.clear();
        if shape {
            self.work
                .eigen_into(&self.a, m, v, &mut self.vals, &mut self.vecs, &mut self.res)?;
        } else {
            self.vals = self.work.eigenvalues(&self.a, m, v)?;
        }
        let mut best: Option<(usize, f64)> = None;
        for (j, l) in self.vals.iter().enumerate() {
            if l.im <= 1e-9 * l.norm().max(1e-300) {
                continue;
            }
            let score = match near {
                Some(z) => -(*l - z).norm(),
                None => l.re,
            };
            if best.is_none_or(|(_, s)| score > s) {
                best = Some((j, score));
            }
        }
        let (j, _) = best.ok_or_else(|| {
            stopped(
                "quasi-linear analysis",
                f64::NAN,
                v,
                "the system has no oscillatory eigenvalue",
            )
        })?;
        let lambda = self.vals[j];
        let shape = if shape {
            let q: Vec<C64> = (0..n).map(|r| self.vecs[r * m + j]).collect();
            let r = self
                .reference
                .iter()
                .fold(C64::new(0.0, 0.0), |s, &(i, c)| s + q[i] * c);
            if r.norm() == 0.0 {
                return Err(stopped(
                    "quasi-linear analysis",
                    f64::NAN,
                    v,
                    "the critical mode does not move the reference coordinate",
                ));
            }
            self.pair = Some(Pair {
                lambda,
                vector: (0..m).map(|k| self.vecs[k * m + j] / r).collect(),
            });
            q.into_iter().map(|z| z / r).collect()
        } else {
            Vec::new()
        };
        Ok(Critical { lambda, shape })
    }

    /// Refine the followed pair `pair` on the state matrix of `lin` at speed `v` (left in
    /// `self.a`); false when Newton's method fails or the pair stops oscillating.
    fn refine_pair(&mut self, lin: &super::linear::LinearModel, v: f64, pair: &mut Pair) -> bool {
        let m = 2 * lin.n();
        if lin.state_matrix_into(v, &mut self.a).is_err() || pair.vector.len() != m {
            return false;
        }
        let ok = self
            .pair_work
            .refine(
                &self.a,
                m,
                &self.reference,
                &mut pair.lambda,
                &mut pair.vector,
                1e-9,
                PAIR_ITERATIONS,
            )
            .is_ok();
        ok && pair.lambda.im > 1e-9 * pair.lambda.norm()
    }

    /// Speed in \[speed_min, speed_max\] where the followed pair `pair` of `lin` has zero real
    /// part, by Newton's method on Re λ(V) with the exact derivative ∂λ/∂V = (Jacobian of the
    /// bordered eigen system)⁻¹·(∂A/∂V)v, ∂A/∂V having only the block M⁻¹C₁/V². `None` (the
    /// caller brackets instead) when the iteration leaves the range, stalls or loses the pair;
    /// on success `pair` is the pair at the returned speed, whose distance to the root is the
    /// last Newton step, below 1e-3 of the speed tolerance.
    fn solve_speed_newton(
        &mut self,
        lin: &super::linear::LinearModel,
        guess: f64,
        pair: &mut Pair,
    ) -> Option<f64> {
        let (lo, hi) = (self.opts.speed_min, self.opts.speed_max);
        let n = lin.n();
        let c1 = lin.minv_damping_per_speed();
        let mut v = guess.clamp(lo, hi);
        for _ in 0..SPEED_ITERATIONS {
            if !self.refine_pair(lin, v, pair) {
                return None;
            }
            self.apv.clear();
            self.apv.resize(2 * n, C64::new(0.0, 0.0));
            let inv_v2 = 1.0 / (v * v);
            for i in 0..n {
                let row = &c1[i * n..(i + 1) * n];
                let s = row
                    .iter()
                    .zip(&pair.vector[n..])
                    .fold(C64::new(0.0, 0.0), |s, (c, z)| s + z * *c);
                self.apv[n + i] = s * inv_v2;
            }
            let d = self.pair_work.derivative(&self.apv)?.re;
            if !(d.is_finite() && d != 0.0) {
                return None;
            }
            let step = -pair.lambda.re / d;
            let next = v + step.clamp(-0.25 * v, 0.25 * v);
            if !(next >= lo && next <= hi) {
                return None;
            }
            // A step below 1e-3 of the tolerance: v is the root to that accuracy, and the pair
            // is the one at v.
            if (next - v).abs() < 1e-3 * self.opts.speed_tolerance {
                return Some(v);
            }
            v = next;
        }
        None
    }

    /// Speed in \[speed_min, speed_max\] nearest `guess` where the critical pair of `lin` has zero
    /// real part, and that pair.
    fn solve_speed(
        &mut self,
        lin: &super::linear::LinearModel,
        guess: f64,
        near: Option<C64>,
    ) -> Result<(f64, C64)> {
        let (lo, hi) = (self.opts.speed_min, self.opts.speed_max);
        let mut near = near;
        let eval = |s: &mut Self, v: f64, near: &mut Option<C64>| -> Result<f64> {
            let c = s.critical(lin, v, *near, false)?;
            *near = Some(c.lambda);
            Ok(c.lambda.re)
        };
        let v0 = guess.clamp(lo, hi);
        let g0 = eval(self, v0, &mut near)?;
        let near0 = near;
        // Bracket outwards from the guess, both sides in turn, the step growing.
        let mut step = 0.01 * v0.max(1.0);
        let (mut a, mut ga) = (v0, g0);
        let (mut up, mut gup, mut near_up) = (v0, g0, near0);
        let (mut down, mut gdown, mut near_down) = (v0, g0, near0);
        let mut found = g0 == 0.0;
        let mut b = v0;
        let mut gb = g0;
        let mut iterations = 0;
        while !found {
            iterations += 1;
            if iterations > self.opts.max_iterations || (up >= hi && down <= lo) {
                return Err(CoreError::Stopped(format!(
                    "no speed in [{lo}, {hi}] m/s puts the critical pair \
                     on the imaginary axis (searched from {v0:.4} m/s; Re λ = {g0:.4e} 1/s there)"
                )));
            }
            if up < hi {
                let v = (up + step).min(hi);
                let g = eval(self, v, &mut near_up)?;
                if g.signum() != gup.signum() {
                    (a, ga, b, gb) = (up, gup, v, g);
                    near = near_up;
                    found = true;
                    continue;
                }
                (up, gup) = (v, g);
            }
            if down > lo {
                let v = (down - step).max(lo);
                let g = eval(self, v, &mut near_down)?;
                if g.signum() != gdown.signum() {
                    (a, ga, b, gb) = (down, gdown, v, g);
                    near = near_down;
                    found = true;
                    continue;
                }
                (down, gdown) = (v, g);
            }
            step *= 1.6;
        }
        #[allow(clippy::float_cmp)] // b is v0 itself when the bracket never moved
        if gb == 0.0 && b == v0 {
            let c = self.critical(lin, v0, near0, false)?;
            return Ok((v0, c.lambda));
        }
        // Illinois regula falsi on the bracket [a, b].
        let mut side = 0;
        for _ in 0..self.opts.max_iterations {
            let v = (a * gb - b * ga) / (gb - ga);
            let g = eval(self, v, &mut near)?;
            if g == 0.0 || (b - a).abs() < self.opts.speed_tolerance {
                let c = self.critical(lin, v, near, false)?;
                return Ok((v, c.lambda));
            }
            if g.signum() == gb.signum() {
                (b, gb) = (v, g);
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                (a, ga) = (v, g);
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
            if (b - a).abs() < self.opts.speed_tolerance {
                let v = if ga.abs() < gb.abs() { a } else { b };
                let c = self.critical(lin, v, near, false)?;
                return Ok((v, c.lambda));
            }
        }
        Err(CoreError::Stopped(format!(
            "the speed solve did not converge in {} iterations \
             (bracket [{a:.6}, {b:.6}] m/s)",
            self.opts.max_iterations
        )))
    }

    /// Element amplitudes of the mode `shape` at reference amplitude `amp`.
    fn amplitudes(&self, shape: &[C64], amp: f64) -> Vec<f64> {
        self.tracked
            .iter()
            .map(|t| (amp * row_amplitude(&t.row, shape)).max(amp * 1e-9))
            .collect()
    }

    /// One evaluation of the fixed-point map g at the iterate (element amplitudes `x`,
    /// frequency `w`, and the creepage amplitudes and speed in `self.motion`,
    /// `self.motion_speed`): the linear model, the speed with the critical pair on the imaginary
    /// axis (from speed `v` and pair `near`), and the element amplitudes, frequency and creepage
    /// amplitudes of that pair's mode shape.
    fn map(&mut self, amp: f64, x: &[f64], w: f64, v: f64, near: Option<C64>) -> Result<MapValue> {
        let lin = self
            .linearise(x, w)
            .map_err(|e| stopped("quasi-linear analysis", amp, v, e))?;
        let followed = match self.pair.take().filter(|_| self.follow) {
            Some(mut p) => self.solve_speed_newton(&lin, v, &mut p).map(|vs| (vs, p)),
            None => None,
        };
        let (speed, critical) = match followed {
            Some((vs, p)) => {
                let c = Critical {
                    lambda: p.lambda,
                    shape: p.vector[..lin.n()].to_vec(),
                };
                self.pair = Some(p);
                (vs, c)
            }
            None => {
                let (vs, lambda) = self
                    .solve_speed(&lin, v, near)
                    .map_err(|e| stopped("quasi-linear analysis", amp, v, e))?;
                (vs, self.critical(&lin, vs, Some(lambda), true)?)
            }
        };
        Ok(MapValue {
            x: self.amplitudes(&critical.shape, amp),
            w: critical.lambda.im,
            motion: self.motion_of(&critical.shape, amp),
            lin,
            speed,
            critical,
        })
    }

    /// Relative change from the iterate (`x`, `w`, `self.motion`, `self.motion_speed`) to its
    /// image `g` under the map \[-\]: the largest over the element amplitudes, the frequency, the
    /// creepage amplitudes and (with creep saturation) the speed.
    fn change(&self, x: &[f64], w: f64, g: &MapValue) -> f64 {
        x.iter()
            .zip(&g.x)
            .map(|(a, b)| (a - b).abs() / b.abs().max(1e-300))
            .fold((g.w - w).abs() / g.w, f64::max)
            .max(self.motion_change(&g.motion))
            .max(if self.motion.iter().any(Option::is_some) {
                (g.speed - self.motion_speed).abs() / g.speed
            } else {
                0.0
            })
    }

    /// The iterate as one real vector: element amplitudes, frequency, then (re, im) of each
    /// saturating element's creepage amplitudes and their speed when any are set.
    fn pack(x: &[f64], w: f64, motion: &[Option<[C64; 3]>], speed: f64) -> Vec<f64> {
        let mut u: Vec<f64> = x.to_vec();
        u.push(w);
        for z in motion.iter().flatten() {
            for c in z {
                u.extend([c.re, c.im]);
            }
        }
        if motion.iter().any(Option::is_some) {
            u.push(speed);
        }
        u
    }

    /// Set the iterate from the vector `u` of [`Self::pack`]'s layout (with the current motion's
    /// set elements): `x`, `w`, `self.motion` and `self.motion_speed`.
    fn unpack(&mut self, u: &[f64], amp: f64, x: &mut [f64], w: &mut f64) {
        let n = x.len();
        for (xe, &ue) in x.iter_mut().zip(u) {
            *xe = ue.max(amp * 1e-9);
        }
        *w = u[n];
        let mut k = n + 1;
        for z in self.motion.iter_mut().flatten() {
            for c in z.iter_mut() {
                *c = C64::new(u[k], u[k + 1]);
                k += 2;
            }
        }
        if k < u.len() {
            self.motion_speed = u[k];
        }
    }

    /// Scales of the unknowns of [`Self::pack`]'s layout: each element amplitude, the
    /// frequency, each saturating element's largest creepage amplitude, the speed.
    fn scales(u: &[f64], n: usize, motion: &[Option<[C64; 3]>]) -> Vec<f64> {
        let mut s: Vec<f64> = u[..=n].iter().map(|a| a.abs().max(1e-300)).collect();
        for z in motion.iter().flatten() {
            let m = z.iter().map(|c| c.norm()).fold(0.0, f64::max).max(1e-300);
            s.extend(std::iter::repeat_n(m, 6));
        }
        if s.len() < u.len() {
            s.push(u[u.len() - 1].abs().max(1e-300));
        }
        s
    }

    /// Newton's method on F(u) = (u − g(u))/s = 0, the fixed point of the map g in the scaled
    /// unknowns u/s of [`Self::pack`], from the iterate (`x`, `w`, `self.motion`) whose image
    /// `g0` is known: the Jacobian of F by forward differences (relative step
    /// [`NEWTON_STEP`], each evaluation starting from the same followed pair), the step limited
    /// to [`NEWTON_TRUST`] of each unknown's scale and halved until ‖F‖∞ decreases. On success
    /// the iterate is the last one and the map value at it is returned (its change below the
    /// tolerance); `None` when a step does not reduce ‖F‖, an evaluation fails or
    /// [`NEWTON_ITERATIONS`] pass, with the iterate restored to the start.
    #[allow(clippy::too_many_arguments)]
    fn newton(
        &mut self,
        amp: f64,
        x: &mut [f64],
        w: &mut f64,
        g0: MapValue,
        evaluations: &mut usize,
    ) -> Option<MapValue> {
        let n = x.len();
        let start = (x.to_vec(), *w, self.motion.clone(), self.motion_speed);
        let mut u = Self::pack(x, *w, &self.motion, self.motion_speed);
        let m = u.len();
        let s = Self::scales(&u, n, &self.motion);
        let residual = |u: &[f64], g: &MapValue, motion: &[Option<[C64; 3]>]| -> Vec<f64> {
            let gu = Self::pack(&g.x, g.w, motion, g.speed);
            u.iter()
                .zip(&gu)
                .zip(&s)
                .map(|((a, b), sc)| (a - b) / sc)
                .collect()
        };
        let norm = |f: &[f64]| f.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
        let mut g = g0;
        let mut f = residual(&u, &g, &g.motion.clone());
        let mut jac = vec![C64::new(0.0, 0.0); m * m];
        let mut piv = vec![0; m];
        let mut ut = u.clone();
        let ok = 'newton: {
            for _ in 0..NEWTON_ITERATIONS {
                if self.change(x, *w, &g) < self.opts.tolerance {
                    break 'newton true;
                }
                let (v, near, pair) = (g.speed, Some(g.critical.lambda), self.pair.clone());
                let (x0, w0, motion0, speed0) =
                    (x.to_vec(), *w, self.motion.clone(), self.motion_speed);
                // Forward-difference Jacobian of F, column by column.
                for j in 0..m {
                    ut.copy_from_slice(&u);
                    ut[j] += NEWTON_STEP * s[j];
                    self.unpack(&ut, amp, x, w);
                    self.pair = pair.clone();
                    *evaluations += 1;
                    let Ok(gj) = self.map(amp, x, *w, v, near) else {
                        break 'newton false;
                    };
                    let fj = residual(&ut, &gj, &gj.motion.clone());
                    for i in 0..m {
                        jac[i * m + j] = C64::new((fj[i] - f[i]) / NEWTON_STEP, 0.0);
                    }
                }
                if !crate::linalg::lu::lu_factor_in_place(&mut jac, &mut piv, m) {
                    break 'newton false;
                }
                let mut d: Vec<C64> = f.iter().map(|&fi| C64::new(-fi, 0.0)).collect();
                crate::linalg::lu::lu_solve(&jac, &piv, m, &mut d);
                let largest = d.iter().fold(0.0_f64, |a, z| a.max(z.re.abs()));
                if !largest.is_finite() {
                    break 'newton false;
                }
                let mut t = (NEWTON_TRUST / largest).min(1.0);
                let f_norm = norm(&f);

                let mut accepted = false;
                for _ in 0..NEWTON_HALVINGS {
                    for (k, uk) in ut.iter_mut().enumerate() {
                        *uk = u[k] + t * d[k].re * s[k];
                    }
                    x.copy_from_slice(&x0);
                    (*w, self.motion, self.motion_speed) = (w0, motion0.clone(), speed0);
                    self.unpack(&ut, amp, x, w);
                    self.pair = pair.clone();
                    *evaluations += 1;
                    if let Ok(gt) = self.map(amp, x, *w, v, near) {
                        let ft = residual(&ut, &gt, &gt.motion.clone());
                        if norm(&ft) < (1.0 - 1e-4 * t) * f_norm {
                            u.copy_from_slice(&ut);
                            (f, g) = (ft, gt);
                            accepted = true;
                            break;
                        }
                    }
                    t *= 0.5;
                }
                if !accepted {
                    break 'newton false;
                }
            }
            self.change(x, *w, &g) < self.opts.tolerance
        };
        if ok {
            Some(g)
        } else {
            x.copy_from_slice(&start.0);
            (*w, self.motion, self.motion_speed) = (start.1, start.2, start.3);
            self.pair = None;
            None
        }
    }

    /// The limit cycle at reference amplitude `amp`, starting from speed `v` and pair `near`.
    ///
    /// The fixed point a = g(a) of the element amplitudes (with the frequency, and the creepage
    /// amplitudes and speed of saturating creep) is iterated by substitution while it contracts
    /// fast; where it contracts slowly or not at all (estimated from the last
    /// [`RATE_WINDOW`] changes after [`NEWTON_AFTER`] iterations, or still unconverged at
    /// iteration [`RELAX_AFTER`]) it switches once to Newton's method on a − g(a) = 0
    /// ([`Self::newton`]), and when that fails it goes on with the substitution, relaxed to ½
    /// and then ¼. The point's `iterations` count every evaluation of g.
    fn point(
        &mut self,
        amp: f64,
        v: f64,
        near: Option<C64>,
        x0: Option<&[f64]>,
    ) -> Result<(QuasiLinearPoint, C64)> {
        let mut w = near.map_or(self.opts.base.frequency, |z| z.im);
        let mut x: Vec<f64> = match x0 {
            Some(x) => x.iter().map(|xe| xe * amp).collect(),
            None => vec![amp; self.tracked.len()],
        };
        let (mut v, mut near) = (v, near);
        // The creepages start from the last accepted cycle's mode shape, else linear creep.
        self.motion = match self.accepted_shape.clone() {
            Some(shape) => self.motion_of(&shape, amp),
            None => vec![None; self.tracked.len()],
        };
        self.motion_speed = v;
        // Follow the start pair when it is the one asked for.
        self.pair = match (near, &self.accepted) {
            (Some(z), Some(p)) if p.lambda == z => Some(p.clone()),
            _ => None,
        };
        let mut changes: Vec<f64> = Vec::new();
        let mut evaluations = 0;
        let mut newton_tried = false;
        // The iterate with the smallest change so far: where Newton's method starts.
        let mut best: Option<Best> = None;
        let mut it = 0;
        while it < self.opts.max_iterations {
            it += 1;
            evaluations += 1;
            let pair_before = self.pair.clone();
            let g = self.map(amp, &x, w, v, near)?;
            let change = self.change(&x, w, &g);
            let converged = change < self.opts.tolerance;
            if best.as_ref().is_none_or(|b| change < b.change) {
                best = Some(Best {
                    change,
                    x: x.clone(),
                    w,
                    motion: self.motion.clone(),
                    motion_speed: self.motion_speed,
                    pair: pair_before,
                    v,
                    near,
                });
            }
            // Newton's method once the substitution is seen to diverge, to contract slowly (more
            // iterations left than a few Newton steps cost) or not at all.
            let slow = !converged
                && !newton_tried
                && self
                    .motion
                    .iter()
                    .zip(&g.motion)
                    .all(|(a, b)| a.is_some() == b.is_some())
                && (it >= RELAX_AFTER
                    || changes.last().is_some_and(|&c| change > DIVERGING * c)
                    || (it >= NEWTON_AFTER && {
                        let k = changes.len();
                        let rate =
                            (change / changes[k - RATE_WINDOW]).powf(1.0 / RATE_WINDOW as f64);
                        let unknowns = (Self::pack(&x, w, &self.motion, 0.0).len() + 1) as f64;
                        rate >= 1.0
                            || (self.opts.tolerance / change).ln() / rate.ln()
                                > NEWTON_WORTH * unknowns
                    }));
            changes.push(change);
            let g = if slow {
                newton_tried = true;
                // Start from the best iterate when the last one is worse.
                let g = match best.take() {
                    Some(b) if b.change < change => {
                        (x, w, self.motion, self.motion_speed) =
                            (b.x, b.w, b.motion, b.motion_speed);
                        (v, near, self.pair) = (b.v, b.near, b.pair);
                        evaluations += 1;
                        self.map(amp, &x, w, v, near)?
                    }
                    _ => g,
                };
                match self.newton(amp, &mut x, &mut w, g, &mut evaluations) {
                    Some(g) => g,
                    None => {
                        // Back to the substitution from where Newton started.
                        evaluations += 1;
                        self.map(amp, &x, w, v, near)?
                    }
                }
            } else {
                g
            };
            let change = self.change(&x, w, &g);
            // Relax after many iterations (an oscillating fixed point).
            let relax = if it > 80 {
                0.25
            } else if it > RELAX_AFTER {
                0.5
            } else {
                1.0
            };
            let vs = g.speed;
            x = x
                .iter()
                .zip(&g.x)
                .map(|(a, b)| a + relax * (b - a))
                .collect();
            w += relax * (g.w - w);
            self.motion = self
                .motion
                .iter()
                .zip(g.motion)
                .map(|(a, b)| match (a, b) {
                    (Some(a), Some(b)) => Some([0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * relax)),
                    (_, b) => b,
                })
                .collect();
            self.motion_speed = vs;
            v = vs;
            near = Some(g.critical.lambda);
            if change < self.opts.tolerance {
                return self.converged_point(&g.lin, g.critical, amp, v, x, w, evaluations);
            }
        }
        Err(stopped(
            "quasi-linear analysis",
            amp,
            v,
            format!(
                "the element amplitudes did not become consistent with the mode shape in {} \
                 iterations (substitution, with Newton's method tried: {newton_tried})",
                self.opts.max_iterations
            ),
        ))
    }

    /// The residual of the extended system at z = (u, A, V) (u in [`Self::pack`]'s layout):
    /// (u − g(u; A, V))/s with g's speed solve replaced by V itself, then Re λ/Im λ of the
    /// critical pair at V, then the arclength condition tᵀ((A, V) − (A_p, V_p))/(s_A, s_V) = 0.
    /// The pair is followed from `pair` (or found nearest `near` by a full eigen decomposition);
    /// `None` when the model cannot be linearised there or the pair is lost.
    #[allow(clippy::too_many_arguments)]
    fn arc_residual(
        &mut self,
        z: &[f64],
        s: &[f64],
        x: &mut [f64],
        w: &mut f64,
        arc: &Arc,
        pair: &Option<Pair>,
        near: C64,
    ) -> Option<(Vec<f64>, MapValue)> {
        let m = z.len() - 2;
        let (amp, v) = (z[m], z[m + 1]);
        if !(amp > 0.0 && v >= self.opts.speed_min && v <= self.opts.speed_max) {
            return None;
        }
        self.unpack(&z[..m], amp, x, w);
        let lin = self.linearise(x, *w).ok()?;
        let followed = pair
            .clone()
            .filter(|_| self.follow)
            .and_then(|mut p| self.refine_pair(&lin, v, &mut p).then_some(p));
        let critical = match followed {
            Some(p) => {
                let c = Critical {
                    lambda: p.lambda,
                    shape: p.vector[..lin.n()].to_vec(),
                };
                self.pair = Some(p);
                c
            }
            None => self.critical(&lin, v, Some(near), true).ok()?,
        };
        let g = MapValue {
            x: self.amplitudes(&critical.shape, amp),
            w: critical.lambda.im,
            motion: self.motion_of(&critical.shape, amp),
            lin,
            speed: v,
            critical,
        };
        let gu = Self::pack(&g.x, g.w, &g.motion, v);
        let mut f: Vec<f64> = z[..m]
            .iter()
            .zip(&gu)
            .zip(s)
            .map(|((a, b), sc)| (a - b) / sc)
            .collect();
        f.push(g.critical.lambda.re / g.critical.lambda.im.abs().max(1e-300));
        f.push(
            arc.tangent[0] * (amp - arc.predicted[0]) / arc.scale[0]
                + arc.tangent[1] * (v - arc.predicted[1]) / arc.scale[1],
        );
        f.iter().all(|v| v.is_finite()).then_some((f, g))
    }

    /// One pseudo-arclength step of the branch: the limit cycle on the line through the
    /// prediction `arc.predicted` (amplitude \[m\], speed \[m/s\]) normal to the tangent, by
    /// Newton's method on the extended system of [`Self::arc_residual`] (amplitude and speed
    /// unknowns besides the fixed point's, the speed solve replaced by Re λ = 0), started from
    /// the element amplitudes `x_pred` (relative to A), frequency `w`, the creepages of the last
    /// accepted mode shape and pair `near`. Passes folds of the curve in amplitude, where the
    /// continuation in A cannot.
    fn arc_point(
        &mut self,
        arc: &Arc,
        x_pred: &[f64],
        w0: f64,
        near: C64,
    ) -> Result<(QuasiLinearPoint, C64)> {
        let (amp0, v0) = (arc.predicted[0], arc.predicted[1]);
        let fail = |why: &str| stopped("quasi-linear analysis (arclength step)", amp0, v0, why);
        let mut x: Vec<f64> = x_pred.iter().map(|r| r * amp0).collect();
        let mut w = w0;
        self.motion = match self.accepted_shape.clone() {
            Some(shape) => self.motion_of(&shape, amp0),
            None => vec![None; self.tracked.len()],
        };
        self.motion_speed = v0;
        let mut pair = self.accepted.clone();
        let mut z = Self::pack(&x, w, &self.motion, v0);
        let m = z.len();
        let mut s = Self::scales(&z, x.len(), &self.motion);
        z.extend([amp0, v0]);
        s.extend(arc.scale);
        let norm = |f: &[f64]| f.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
        let (mut f, mut g) = self
            .arc_residual(&z, &s[..m], &mut x, &mut w, arc, &pair, near)
            .ok_or_else(|| fail("the predicted cycle cannot be evaluated"))?;
        let k = m + 2;
        let mut jac = vec![C64::new(0.0, 0.0); k * k];
        let mut piv = vec![0; k];
        let mut zt = z.clone();
        let mut evaluations = 1;
        let mut converged = false;
        self.arc_steps = 0;
        for _ in 0..NEWTON_ITERATIONS {
            self.arc_steps += 1;
            pair = self.pair.clone();
            let lambda = g.critical.lambda;
            for j in 0..k {
                zt.copy_from_slice(&z);
                zt[j] += NEWTON_STEP * s[j];
                evaluations += 1;
                let (fj, _) = self
                    .arc_residual(&zt, &s[..m], &mut x, &mut w, arc, &pair, lambda)
                    .ok_or_else(|| fail("a difference step of the Jacobian failed"))?;
                for i in 0..k {
                    jac[i * k + j] = C64::new((fj[i] - f[i]) / NEWTON_STEP, 0.0);
                }
            }
            if !crate::linalg::lu::lu_factor_in_place(&mut jac, &mut piv, k) {
                return Err(fail("the extended system's Jacobian is singular"));
            }
            let mut d: Vec<C64> = f.iter().map(|&fi| C64::new(-fi, 0.0)).collect();
            crate::linalg::lu::lu_solve(&jac, &piv, k, &mut d);
            let largest = d.iter().fold(0.0_f64, |a, z| a.max(z.re.abs()));
            if !largest.is_finite() {
                return Err(fail("the Newton step is not finite"));
            }
            let mut t = (NEWTON_TRUST / largest).min(1.0);
            let f_norm = norm(&f);
            let mut accepted = false;
            for _ in 0..NEWTON_HALVINGS {
                for (i, zi) in zt.iter_mut().enumerate() {
                    *zi = z[i] + t * d[i].re * s[i];
                }
                evaluations += 1;
                if let Some((ft, gt)) =
                    self.arc_residual(&zt, &s[..m], &mut x, &mut w, arc, &pair, lambda)
                {
                    if norm(&ft) < (1.0 - 1e-4 * t) * f_norm {
                        z.copy_from_slice(&zt);
                        (f, g) = (ft, gt);
                        accepted = true;
                        break;
                    }
                }
                t *= 0.5;
            }
            if !accepted {
                return Err(fail("a Newton step did not reduce the residual"));
            }
            // The unknowns' last step and the residual both small: converged to the tolerance.
            if t * largest < self.opts.tolerance && norm(&f) < self.opts.tolerance {
                converged = true;
                break;
            }
            if norm(&f) < 1e-3 * self.opts.tolerance {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(fail(&format!(
                "Newton's method on the extended system did not converge in {NEWTON_ITERATIONS} steps"
            )));
        }
        let (amp, v) = (z[m], z[m + 1]);
        // The iterate at the solution, and the pair there (from the last evaluation).
        self.unpack(&z[..m], amp, &mut x, &mut w);
        self.converged_point(&g.lin, g.critical, amp, v, x, w, evaluations)
    }

    /// The point at a converged fixed point: the critical pair `c` of the map's last evaluation
    /// verified on its linear model `lin`, and the growth slope ∂Re λ/∂A that classifies the
    /// cycle. `amp` \[m\] or \[rad\], `v` \[m/s\], element amplitudes `x`, frequency `w` \[rad/s\].
    #[allow(clippy::too_many_arguments)]
    fn converged_point(
        &mut self,
        lin: &LinearModel,
        c: Critical,
        amp: f64,
        v: f64,
        x: Vec<f64>,
        w: f64,
        evaluations: usize,
    ) -> Result<(QuasiLinearPoint, C64)> {
        self.verify_pair(lin, v, amp)?;
        let slope = self.growth_slope(amp, &x, w, v, c.lambda)?;
        Ok((
            QuasiLinearPoint {
                amplitude: amp,
                speed: v,
                frequency: c.lambda.im,
                growth_slope: slope,
                stable: slope < 0.0,
                element_amplitudes: x,
                iterations: evaluations,
                mode_shape: c.shape,
            },
            c.lambda,
        ))
    }

    /// ∂Re λ/∂A at fixed speed, mode shape and frequency (central difference, ±0.1 %; the
    /// creepage amplitudes scaled with A).
    fn growth_slope(&mut self, amp: f64, x: &[f64], w: f64, v: f64, near: C64) -> Result<f64> {
        let h = 1e-3;
        let mut re = [0.0; 2];
        let motion = self.motion.clone();
        let motion_speed = self.motion_speed;
        for (k, f) in [1.0 + h, 1.0 - h].into_iter().enumerate() {
            self.motion = motion.iter().map(|m| m.map(|z| z.map(|c| c * f))).collect();
            self.motion_speed = v;
            let xs: Vec<f64> = x.iter().map(|xe| xe * f).collect();
            let lin = self
                .linearise(&xs, w)
                .map_err(|e| stopped("quasi-linear analysis", amp * f, v, e))?;
            let mut followed = self.pair.clone();
            let refined = match followed.as_mut() {
                Some(p) => self.refine_pair(&lin, v, p),
                None => false,
            };
            re[k] = match followed {
                Some(p) if refined => p.lambda.re,
                _ => self.critical(&lin, v, Some(near), false)?.lambda.re,
            };
        }
        self.motion = motion;
        self.motion_speed = motion_speed;
        Ok((re[0] - re[1]) / (2.0 * h * amp))
    }

    /// Check once per point that the followed pair is the one a full eigen decomposition picks
    /// (the oscillatory eigenvalue nearest it, to 1e-9 relative), so that Newton's method
    /// cannot have wandered to another mode; on a mismatch the point is refused (the
    /// continuation then halves its step).
    fn verify_pair(&mut self, lin: &super::linear::LinearModel, v: f64, amp: f64) -> Result<()> {
        let Some(p) = self.pair.clone() else {
            return Ok(());
        };
        let full = self.critical(lin, v, Some(p.lambda), false)?.lambda;
        if (full - p.lambda).norm() > 1e-9 * p.lambda.norm().max(1.0) {
            self.pair = None;
            return Err(stopped(
                "quasi-linear analysis",
                amp,
                v,
                format!(
                    "the followed critical pair {} 1/s is not an eigenvalue of the system \
                     (nearest {full} 1/s)",
                    p.lambda
                ),
            ));
        }
        Ok(())
    }
}

/// The quasi-linear limit cycle at one reference amplitude `amplitude` \[m\]: the speed \[m/s\]
/// and frequency where the quasi-linear system with consistent element amplitudes has a pair on
/// the imaginary axis, searched from `options.speed_guess` (or the rightmost pair at the
/// middle of the speed range).
///
/// # Errors
/// `InvalidInput`/`InvalidArgument` for bad options; [`CoreError::Stopped`] saying where and why
/// when no consistent crossing is found.
pub fn limit_cycle_at(
    model: &CompiledModel,
    amplitude: f64,
    options: &QuasiLinearOptions,
) -> Result<QuasiLinearPoint> {
    let mut s = Solver::new(model, options)?;
    let v = options
        .speed_guess
        .unwrap_or(0.5 * (options.speed_min + options.speed_max));
    Ok(s.point(amplitude, v, None, None)?.0)
}

/// Extreme speed over `pts` by `key` (−1 minimum, +1 maximum) with a parabola at an interior
/// extremum.
fn extremum(pts: &[&QuasiLinearPoint], sign: f64) -> Option<BranchPoint> {
    let (k, _) = pts
        .iter()
        .enumerate()
        .max_by(|a, b| (sign * a.1.speed).total_cmp(&(sign * b.1.speed)))?;
    if k == 0 || k + 1 == pts.len() {
        return Some(BranchPoint {
            speed: pts[k].speed,
            amplitude: pts[k].amplitude,
            fold: false,
        });
    }
    // Parabola V(A) through the three points around the extremum.
    let (a0, a1, a2) = (pts[k - 1].amplitude, pts[k].amplitude, pts[k + 1].amplitude);
    let (v0, v1, v2) = (pts[k - 1].speed, pts[k].speed, pts[k + 1].speed);
    let d01 = (v1 - v0) / (a1 - a0);
    let d12 = (v2 - v1) / (a2 - a1);
    let c2 = (d12 - d01) / (a2 - a0);
    // Only a strict interior extremum is a fold; a plateau (a dead band's, where V does not
    // change with A) or its edge is not.
    let tol = 1e-6 * v1.abs().max(1.0);
    let strict = sign * (v1 - v0) > tol && sign * (v1 - v2) > tol;
    if !strict {
        return Some(BranchPoint {
            speed: v1,
            amplitude: a1,
            fold: false,
        });
    }
    let (mut speed, mut amplitude) = (v1, a1);
    if c2 != 0.0 && c2.is_finite() {
        let c1 = d01 - c2 * (a0 + a1);
        let a_ext = -c1 / (2.0 * c2);
        if a_ext > a0 && a_ext < a2 {
            amplitude = a_ext;
            speed = v0 + (a_ext - a0) * (d01 + c2 * (a_ext - a1));
        }
    }
    Some(BranchPoint {
        speed,
        amplitude,
        fold: true,
    })
}

/// Points A (lowest speed of any cycle) and B (highest speed of a stable cycle) of a branch.
pub fn points_a_b(points: &[QuasiLinearPoint]) -> (Option<BranchPoint>, Option<BranchPoint>) {
    let all: Vec<&QuasiLinearPoint> = points.iter().collect();
    let a = extremum(&all, -1.0);
    // B over the longest run of stable points that holds the fastest stable point.
    let fastest = points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.stable)
        .max_by(|x, y| x.1.speed.total_cmp(&y.1.speed))
        .map(|(i, _)| i);
    let b = fastest.and_then(|i| {
        let mut lo = i;
        while lo > 0 && points[lo - 1].stable {
            lo -= 1;
        }
        let mut hi = i;
        while hi + 1 < points.len() && points[hi + 1].stable {
            hi += 1;
        }
        let run: Vec<&QuasiLinearPoint> = points[lo..=hi].iter().collect();
        let mut b = extremum(&run, 1.0)?;
        // An end of the stable run that is not an end of the branch is a change of stability,
        // not a fold in speed: it stays marked as no fold.
        if !b.fold && (lo > 0 || hi + 1 < points.len()) && run.len() > 1 {
            b.fold = false;
        }
        Some(b)
    });
    (a, b)
}

/// Trace the quasi-linear limit-cycle curve A ↦ (V, ω) from `amplitude_min` to
/// `amplitude_max` by continuation in amplitude (see the module documentation).
///
/// # Errors
/// `InvalidInput`/`InvalidArgument` for bad options or reference; the first point's failure.
/// A failure further on (or a cancellation) ends the branch: it is returned with the points
/// found so far and the error in [`QuasiLinearBranch::error`].
pub fn limit_cycle_branch(
    model: &CompiledModel,
    options: &QuasiLinearOptions,
    cancel: Option<&CancelToken>,
) -> Result<QuasiLinearBranch> {
    branch_with(model, options, cancel, true)
}

/// [`limit_cycle_branch`], with the critical pair followed by Newton's method (`follow`) or
/// found by a full eigen decomposition at every evaluation.
fn branch_with(
    model: &CompiledModel,
    options: &QuasiLinearOptions,
    cancel: Option<&CancelToken>,
    follow: bool,
) -> Result<QuasiLinearBranch> {
    let o = options;
    let mut s = Solver::new(model, o)?;
    s.follow = follow;
    let guess = match o.speed_guess {
        Some(g) => g,
        None => {
            // The linear critical speed of the system at the first amplitude: start there.
            let x = vec![o.amplitude_min; s.tracked.len()];
            let lin = s.linearise(&x, o.base.frequency)?;
            let (v, _) = s.solve_speed(&lin, 0.5 * (o.speed_min + o.speed_max), None)?;
            v
        }
    };
    let (first, mut lambda) = s.point(o.amplitude_min, guess, None, None)?;
    s.accepted = s.pair.take().filter(|q| q.lambda == lambda);
    s.accepted_shape = Some(first.mode_shape.clone());
    let mut points = vec![first];
    let h_min = o.amplitude_step / 64.0;
    let h_max = 2.0 * o.amplitude_step;
    let mut h = o.amplitude_step;
    let mut error = None;
    let span = o.speed_max - o.speed_min;
    while points.len() < o.max_points {
        if should_stop(cancel) {
            error = Some(CoreError::Cancelled {
                completed: points.len(),
            });
            break;
        }
        let last = &points[points.len() - 1];
        if last.amplitude >= o.amplitude_max {
            break;
        }
        let amp = (last.amplitude + h).min(o.amplitude_max);
        // Secant predictor of the speed and of the normalised element amplitudes.
        let (v_pred, x_pred) = if points.len() >= 2 {
            let prev = &points[points.len() - 2];
            let t = (amp - last.amplitude) / (last.amplitude - prev.amplitude);
            let x: Vec<f64> = last
                .element_amplitudes
                .iter()
                .zip(&prev.element_amplitudes)
                .map(|(a, b)| {
                    let (ra, rb) = (a / last.amplitude, b / prev.amplitude);
                    (ra + t * (ra - rb)).max(1e-9)
                })
                .collect();
            (last.speed + t * (last.speed - prev.speed), x)
        } else {
            let x = last
                .element_amplitudes
                .iter()
                .map(|a| a / last.amplitude)
                .collect();
            (last.speed, x)
        };
        let v_pred = v_pred.clamp(o.speed_min, o.speed_max);
        let outcome = s.point(amp, v_pred, Some(lambda), Some(&x_pred));
        match outcome {
            Ok((p, l)) if (p.speed - last.speed).abs() <= 0.05 * span || h <= h_min => {
                let easy = p.iterations <= 6 && (p.speed - v_pred).abs() < 0.005 * span;
                s.accepted_shape = Some(p.mode_shape.clone());
                points.push(p);
                lambda = l;
                s.accepted = s.pair.take().filter(|q| q.lambda == l);
                if easy {
                    h = (h * 1.5).min(h_max);
                }
            }
            Ok(_) | Err(_) if h > h_min => h *= 0.5,
            Ok(_) => unreachable!("accepted above at the minimum step"),
            Err(e) => {
                error = Some(e);
                break;
            }
        }
    }
    // Where the continuation in A found no cycle at the smallest step (a fold of the curve in
    // amplitude: no cycle of a slightly larger A near there), go on by pseudo-arclength steps in
    // the (A, V) plane, with amplitude and speed both unknowns.
    if matches!(error, Some(CoreError::Stopped(_))) && points.len() >= 2 {
        let scale = [o.amplitude_step, 0.01 * span];
        let secant = |p: &QuasiLinearPoint, q: &QuasiLinearPoint| {
            [
                (p.amplitude - q.amplitude) / scale[0],
                (p.speed - q.speed) / scale[1],
            ]
        };
        let d = secant(&points[points.len() - 1], &points[points.len() - 2]);
        let mut ds = d[0].hypot(d[1]);
        let (ds_min, ds_max) = (ds / 64.0, 2.0_f64.max(ds));
        let natural = error.take();
        let first_arc = points.len();
        loop {
            if points.len() >= o.max_points {
                break;
            }
            if should_stop(cancel) {
                error = Some(CoreError::Cancelled {
                    completed: points.len(),
                });
                break;
            }
            let (last, prev) = (&points[points.len() - 1], &points[points.len() - 2]);
            if last.amplitude >= o.amplitude_max || last.amplitude <= o.amplitude_min {
                break;
            }
            let d = secant(last, prev);
            let len = d[0].hypot(d[1]);
            let tangent = [d[0] / len, d[1] / len];
            let arc = Arc {
                predicted: [
                    last.amplitude + ds * tangent[0] * scale[0],
                    last.speed + ds * tangent[1] * scale[1],
                ],
                tangent,
                scale,
            };
            // The next step would leave the speed range: the branch stops there, as the
            // continuation in A does when no speed in the range has a crossing.
            if !(arc.predicted[1] >= o.speed_min && arc.predicted[1] <= o.speed_max) {
                error = Some(match natural.filter(|_| points.len() == first_arc) {
                    Some(e) => e,
                    None => stopped(
                        "quasi-linear analysis (arclength step)",
                        last.amplitude,
                        last.speed,
                        format!(
                            "the branch leaves the speed range [{}, {}] m/s",
                            o.speed_min, o.speed_max
                        ),
                    ),
                });
                break;
            }
            let t = ds / len;
            let x_pred: Vec<f64> = last
                .element_amplitudes
                .iter()
                .zip(&prev.element_amplitudes)
                .map(|(a, b)| {
                    let (ra, rb) = (a / last.amplitude, b / prev.amplitude);
                    (ra + t * (ra - rb)).max(1e-9)
                })
                .collect();
            match s.arc_point(&arc, &x_pred, last.frequency, lambda) {
                Ok((p, l)) => {
                    let easy = s.arc_steps <= 2;
                    s.accepted_shape = Some(p.mode_shape.clone());
                    points.push(p);
                    lambda = l;
                    s.accepted = s.pair.take().filter(|q| q.lambda == l);
                    if easy {
                        ds = (ds * 1.5).min(ds_max);
                    }
                }
                Err(_) if ds > ds_min => ds *= 0.5,
                Err(e) => {
                    error = Some(if points.len() == first_arc {
                        natural.unwrap_or(e)
                    } else {
                        e
                    });
                    break;
                }
            }
        }
    }
    let (point_a, point_b) = points_a_b(&points);
    Ok(QuasiLinearBranch {
        reference: s.reference_name.clone(),
        elements: s.tracked.iter().map(|t| t.name.clone()).collect(),
        points,
        point_a,
        point_b,
        error,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::vehicles::{
        cooperrider_bogie, restrained_wheelset, CooperriderParams, RestrainedWheelsetParams,
    };
    use crate::model::{Element, FlangeSpring, Model, WheelRailContact};
    use std::f64::consts::PI;

    /// Flange clearance δ \[m\] and stiffness k₀ \[N/m\] of the test wheelset (Cooperrider's).
    pub(crate) const FLANGE: (f64, f64) = (9.1e-3, 1.46e7);

    /// Wickens' restrained wheelset with a dead-band flange spring in its wheel/rail element.
    pub(crate) fn flanged_wheelset() -> Model {
        let mut m = restrained_wheelset(&RestrainedWheelsetParams::default()).unwrap();
        for e in &mut m.elements {
            if let Element::WheelRail { contact, .. } = e {
                *contact = Some(Box::new(WheelRailContact {
                    flange: Some(FlangeSpring {
                        clearance: FLANGE.0,
                        stiffness: FLANGE.1,
                    }),
                    ..WheelRailContact::default()
                }));
            }
        }
        m
    }

    /// Critical speed of the restrained wheelset with lateral restraint `ky` from the
    /// Routh–Hurwitz condition of its characteristic quartic, written from the equations
    /// m ÿ + (2f22/V) ẏ + k_y y − 2f22 ψ = 0, I ψ̈ + (2f11 l²/V) ψ̇ + k_ψ ψ + (2f11 l λ/r₀) y = 0.
    fn wickens_critical_speed(p: &RestrainedWheelsetParams, ky: f64) -> f64 {
        let hurwitz = |v: f64| {
            let (cy, cp) = (
                2.0 * p.f22 / v,
                2.0 * p.f11 * p.contact_half_spacing.powi(2) / v,
            );
            let coupling =
                4.0 * p.f11 * p.f22 * p.contact_half_spacing * p.conicity / p.rolling_radius;
            let a4 = p.mass * p.yaw_inertia;
            let a3 = p.mass * cp + p.yaw_inertia * cy;
            let a2 = p.mass * p.yaw_stiffness + cy * cp + p.yaw_inertia * ky;
            let a1 = cy * p.yaw_stiffness + ky * cp;
            let a0 = ky * p.yaw_stiffness + coupling;
            a3 * a2 * a1 - a1 * a1 * a4 - a3 * a3 * a0
        };
        let (mut lo, mut hi) = (1.0, 1000.0);
        assert!(hurwitz(lo) > 0.0 && hurwitz(hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if hurwitz(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    fn dead_band_df(a: f64) -> f64 {
        let (d, k) = FLANGE;
        if a <= d {
            return 0.0;
        }
        let r = d / a;
        k * (1.0 - 2.0 / PI * (r.asin() + r * (1.0 - r * r).sqrt()))
    }

    #[test]
    fn wheelset_branch_matches_the_routh_hurwitz_speed_with_the_flange_df() {
        let model = flanged_wheelset().compile().unwrap();
        let p = RestrainedWheelsetParams::default();
        let opts = QuasiLinearOptions {
            amplitude_min: 2e-3,
            amplitude_max: 0.03,
            amplitude_step: 1e-3,
            speed_max: 400.0,
            ..QuasiLinearOptions::default()
        };
        let b = limit_cycle_branch(&model, &opts, None).unwrap();
        assert!(b.error.is_none(), "{:?}", b.error);
        assert_eq!(b.reference, "contact");
        assert!(b.points.len() > 10);
        for pt in &b.points {
            let expect =
                wickens_critical_speed(&p, p.lateral_stiffness + dead_band_df(pt.amplitude));
            assert!(
                (pt.speed - expect).abs() < 1e-6 * expect,
                "A = {}: {} vs {expect}",
                pt.amplitude,
                pt.speed
            );
        }
        eprintln!("{:?} {:?}", b.point_a, b.point_b);
        for pt in b.points.iter().step_by(4) {
            eprintln!(
                "{:.4e} {:.4} {:.4} {} {:.3e}",
                pt.amplitude, pt.speed, pt.frequency, pt.stable, pt.growth_slope
            );
        }
    }

    /// The branch with the critical pair followed by Newton's method against the same branch with
    /// a full eigen decomposition at every evaluation (the solver before the pair was followed):
    /// the points at the same amplitudes within the speed tolerance and the frequency and element
    /// amplitudes within the fixed point's, the same stability.
    fn assert_follow_matches_full(model: &CompiledModel, opts: &QuasiLinearOptions) {
        let fast = branch_with(model, opts, None, true).unwrap();
        let full = branch_with(model, opts, None, false).unwrap();
        assert!(fast.error.is_none() && full.error.is_none());
        let mut common = 0;
        for p in &fast.points {
            let Some(q) = full
                .points
                .iter()
                .find(|q| (q.amplitude - p.amplitude).abs() < 1e-15)
            else {
                continue;
            };
            common += 1;
            assert!(
                (p.speed - q.speed).abs() < opts.speed_tolerance,
                "{p:?} {q:?}"
            );
            assert!((p.frequency - q.frequency).abs() < 1e-8 * q.frequency);
            for (a, b) in p.element_amplitudes.iter().zip(&q.element_amplitudes) {
                assert!((a - b).abs() <= 1e-8 * b.abs().max(1e-12), "{a} {b}");
            }
            assert_eq!(p.stable, q.stable, "A = {}", p.amplitude);
        }
        assert!(
            common >= fast.points.len().min(full.points.len()) / 2,
            "{common}"
        );
    }

    #[test]
    fn following_the_pair_does_not_move_the_wheelset_branch() {
        let model = flanged_wheelset().compile().unwrap();
        let opts = QuasiLinearOptions {
            amplitude_min: 2e-3,
            amplitude_max: 0.025,
            speed_max: 400.0,
            ..QuasiLinearOptions::default()
        };
        assert_follow_matches_full(&model, &opts);
    }

    #[test]
    fn following_the_pair_does_not_move_the_5dof_branch() {
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let opts = QuasiLinearOptions {
            amplitude_min: 5e-4,
            amplitude_max: 0.006,
            speed_max: 80.0,
            ..QuasiLinearOptions::default()
        };
        assert_follow_matches_full(&model, &opts);
    }

    /// The Cooperrider bogie with the refdata's Vermeulen–Johnson creep (μ = 0.15, axle load
    /// 133.64 kN) in both wheel/rail elements.
    pub(crate) fn vj_cooperrider() -> Model {
        let mut m = cooperrider_bogie(&CooperriderParams::default()).unwrap();
        for e in &mut m.elements {
            if let Element::WheelRail { contact, .. } = e {
                *contact = Some(Box::new(WheelRailContact {
                    creep_law: crate::model::CreepLaw::VermeulenJohnson,
                    friction_coefficient: Some(0.15),
                    axle_load: Some(2.0 * 6.682e4),
                    ..WheelRailContact::default()
                }));
            }
        }
        m
    }

    /// With creep saturation the branch leaves the linear critical speed towards lower speed
    /// (a subcritical Hopf point: unstable cycles), turns at a fold (point A) once the flange
    /// stiffens the motion, and rises as a stable branch. The continuation's fold is at
    /// 53.255 m/s, 9.45 mm (docs/validation/limit_cycles.md).
    #[test]
    fn vj_cooperrider_branch_is_subcritical_with_a_fold() {
        let model = vj_cooperrider().compile().unwrap();
        let opts = QuasiLinearOptions {
            amplitude_min: 5e-5,
            amplitude_max: 0.013,
            amplitude_step: 1e-4,
            speed_min: 30.0,
            speed_max: 150.0,
            ..QuasiLinearOptions::default()
        };
        let b = limit_cycle_branch(&model, &opts, None).unwrap();
        assert!(b.error.is_none(), "{:?}", b.error);
        assert_eq!(b.elements.len(), 4, "{:?}", b.elements);
        // At small amplitude the creep gains tend to 1: the linear critical speed (modal scan).
        let vc = model
            .critical_speed(&Linearization::default(), 1.0, 200.0, 1.0, 1e-8)
            .unwrap()
            .unwrap()
            .speed;
        let first = &b.points[0];
        assert!(
            (first.speed - vc).abs() < 2e-4 * vc,
            "{} vs {vc}",
            first.speed
        );
        assert!(first.speed < vc && !first.stable, "{first:?}");
        // Subcritical: V falls with A and the cycles are unstable up to the flange clearance.
        let inner: Vec<_> = b.points.iter().filter(|p| p.amplitude < FLANGE.0).collect();
        assert!(inner.len() > 20);
        for w in inner.windows(2) {
            assert!(w[1].speed < w[0].speed && !w[1].stable, "{:?}", w[1]);
        }
        // Point A: a fold within 5 % of the continuation's (53.255 m/s, 9.45 mm), then stable
        // cycles at rising speed.
        let a = b.point_a.unwrap();
        eprintln!(
            "point A {a:?}, B {:?}, {} points",
            b.point_b,
            b.points.len()
        );
        assert!(a.fold && (a.speed - 53.255).abs() < 0.05 * 53.255, "{a:?}");
        assert!((a.amplitude - 9.45e-3).abs() < 0.1 * 9.45e-3, "{a:?}");
        let outer: Vec<_> = b
            .points
            .iter()
            .filter(|p| p.amplitude > 1.02 * a.amplitude)
            .collect();
        assert!(outer.len() > 5);
        for w in outer.windows(2) {
            assert!(w[1].speed > w[0].speed && w[1].stable, "{:?}", w[1]);
        }
    }

    #[test]
    fn cooperrider_branch_rises_from_the_linear_critical_speed() {
        let model = cooperrider_bogie(&CooperriderParams::default())
            .unwrap()
            .compile()
            .unwrap();
        let opts = QuasiLinearOptions {
            amplitude_min: 1e-3,
            amplitude_max: 0.02,
            amplitude_step: 5e-4,
            speed_max: 300.0,
            ..QuasiLinearOptions::default()
        };
        let b = limit_cycle_branch(&model, &opts, None).unwrap();
        assert!(b.error.is_none(), "{:?}", b.error);
        // Inside the flange dead band the cycles sit at the linear critical speed (modal scan).
        let vc = model
            .critical_speed(&Linearization::default(), 1.0, 200.0, 1.0, 1e-6)
            .unwrap()
            .unwrap()
            .speed;
        let a = b.point_a.unwrap();
        assert!((a.speed - vc).abs() < 1e-5 * vc, "{} vs {vc}", a.speed);
        assert!(!a.fold);
        for p in b.points.iter().filter(|p| p.amplitude > 1.05 * FLANGE.0) {
            assert!(p.stable && p.speed > vc, "{p:?}");
        }
    }
    /// Study (not a check): the 5 DOF car's curve into the flange and the Vermeulen–Johnson
    /// bogie's stable branch, printed point by point.
    /// `cargo test --release -p freightdyn-core study_ql_curves -- --ignored --nocapture`
    #[test]
    #[ignore = "study: prints the curves"]
    fn study_ql_curves() {
        let which = std::env::var("QL_STUDY").unwrap_or_else(|_| "5dof".into());
        let (model, opts) = if which == "5dof" {
            (
                crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
                    .unwrap()
                    .compile()
                    .unwrap(),
                QuasiLinearOptions {
                    amplitude_min: 0.0121,
                    amplitude_max: 0.0145,
                    amplitude_step: 5e-6,
                    speed_max: 80.0,
                    speed_guess: Some(22.1),
                    ..QuasiLinearOptions::default()
                },
            )
        } else {
            (
                vj_cooperrider().compile().unwrap(),
                QuasiLinearOptions {
                    amplitude_min: 5e-5,
                    amplitude_max: 0.025,
                    amplitude_step: 1e-4,
                    speed_min: 30.0,
                    speed_max: 150.0,
                    ..QuasiLinearOptions::default()
                },
            )
        };
        let t = std::time::Instant::now();
        let b = limit_cycle_branch(&model, &opts, None).unwrap();
        eprintln!(
            "{} points in {:?}; error {:?}",
            b.points.len(),
            t.elapsed(),
            b.error
        );
        eprintln!("A {:?}\nB {:?}", b.point_a, b.point_b);
        eprintln!("elements {:?}", b.elements);
        for p in b.points.iter().rev().step_by(10) {
            eprintln!("{:.6e} {:?}", p.amplitude, p.element_amplitudes);
        }
        for p in &b.points {
            eprintln!(
                "{:.6e} {:.5} {:.5} {} {} {:.3e}",
                p.amplitude,
                p.speed,
                p.frequency / (2.0 * PI),
                p.stable,
                p.iterations,
                p.growth_slope
            );
        }
    }
}
