//! Quasi-linear sinusoidal forced response: the amplitude-dependent frequency response of a
//! nonlinear model to a sinusoidal track input (the report's "Quasi-Linear Frequency Domain
//! Analysis", chapters 2 and 5).
//!
//! For a track input of amplitude a \[m\] at angular frequency ω \[rad/s\] (alignment,
//! cross-level, gauge or profile, acting at every wheelset or profile contact with its delay, as
//! in [`super::response`]) every nonlinear element is replaced by its sinusoidal describing
//! function at its *own* amplitude X_e and at ω. The complex response of the quasi-linear system
//!
//! ```text
//!   x̂ = a · H(ω; DF(X)),        g_e(X) = |J_e x̂ − r_e · a · e^{−iωτ_e}|
//! ```
//!
//! (J_e the element's coordinate row; r_e = 1 where the track input moves the element's
//! coordinate: a wheel/rail element's geometry sees y − y_a at its wheelset under an alignment
//! input, a profile contact's deflection is its coordinate minus the rail's vertical position)
//! must reproduce the amplitudes it was linearised at: X = g(X). This is solved at each frequency
//! in the logarithms u = ln X, r(u) = u − ln g(eᵘ) = 0, either by Newton's method (the Jacobian by
//! forward differences, a step of at most a factor e² per element and backtracking on ‖r‖∞), or by
//! the relaxed fixed point u ← u + ρ·(ln g − u) whose relaxation ρ halves (down to 1/64) when the
//! change does not shrink. The iteration stops when max_e |g_e − X_e|/X_e < tolerance.
//!
//! **Sweep.** The frequencies are solved in the order given, each starting from the previous
//! frequency's solution (natural continuation in frequency). With `both_directions` the sweep is
//! repeated in reverse order from the last solution of the first: where the two sweeps converge to
//! different amplitudes the quasi-linear system has several steady states (the jump phenomenon of a
//! hardening flange, a sticking friction element) and the frequency is flagged in
//! [`ForcedResponse::multiple`]; the flagged band is the jump (hysteresis) region.
//!
//! Where the iteration from the previous solution fails (past a fold the nearest solution is far
//! away: the response jumps), it restarts from the previous amplitudes scaled by 0.3, 3, 0.1 and
//! 10. A frequency where every start fails (iteration limit, a singular Jacobian, an element driven
//! outside its law's range) is kept with its last iterate and `converged = false`, and the sweep
//! goes on from the last converged solution; the first failure is described in
//! [`ForcedResponse::error`]. A cancellation ends the sweep with the frequencies done so far.

use super::checks;
use super::linear::{equivalent_quantities, Excitation, Linearization, Operating};
use super::modal::C64;
use super::quasilinear::should_stop;
use super::response::{ForcedSystem, Output, ProfileContact, TrackInput};
use crate::cancel::CancelToken;
use crate::error::{CoreError, Result};
use crate::model::compile::{CompiledModel, Resolved, Sparse};

/// How the consistent element amplitudes are found at each frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ForcedMethod {
    /// Newton's method in ln X with a forward-difference Jacobian and backtracking.
    #[default]
    Newton,
    /// The relaxed fixed point in ln X.
    FixedPoint,
}

/// Options of the quasi-linear forced response.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedOptions {
    /// Relative tolerance of the element amplitudes, max_e |g_e − X_e|/X_e \[-\].
    pub tolerance: f64,
    /// Iteration limit per frequency.
    pub max_iterations: usize,
    /// Initial relaxation ρ of the fixed point (0 < ρ ≤ 1) \[-\]; also the fallback step of
    /// Newton's method when backtracking fails.
    pub relaxation: f64,
    /// Newton or fixed point.
    pub method: ForcedMethod,
    /// Sweep back in reverse order and flag frequencies with two different steady states.
    pub both_directions: bool,
    /// Overrides, and the starting amplitudes of the first frequency: each nonlinear element
    /// starts at its `elements` entry or the default `amplitude` \[m\] or \[rad\].
    pub base: Linearization,
    /// Vertical-profile contacts (for the `profile` input).
    pub profile: Vec<ProfileContact>,
    /// Outputs computed besides every DOF; empty: every element's force.
    pub outputs: Vec<Output>,
}

impl Default for ForcedOptions {
    fn default() -> Self {
        ForcedOptions {
            tolerance: 1e-10,
            max_iterations: 100,
            relaxation: 1.0,
            method: ForcedMethod::Newton,
            both_directions: false,
            base: Linearization::default(),
            profile: Vec::new(),
            outputs: Vec::new(),
        }
    }
}

/// One sweep over the frequencies, stored in the order of [`ForcedResponse::omega`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sweep {
    /// Complex amplitude of each output for the input a·e^{iωt} at the leading wheelset,
    /// frequencies × outputs \[output unit\] (the input amplitude included, not per metre).
    pub response: Vec<C64>,
    /// Amplitude X_e of each nonlinear element's coordinate, frequencies × elements \[m\] or
    /// \[rad\].
    pub element_amplitudes: Vec<f64>,
    /// Equivalent gains of each nonlinear element, frequencies × elements, each a list of
    /// (quantity, value): one-coordinate elements `stiffness` \[N/m\] and `damping` \[N·s/m\] (or
    /// per radian); wheel/rail elements `conicity` \[-\], `gravitational_stiffness` \[N/m\],
    /// `contact_angle_slope` \[rad/m\], `roll_slope` \[rad/m\].
    pub gains: Vec<Vec<(&'static str, f64)>>,
    /// Linear systems solved at each frequency (over every start tried).
    pub iterations: Vec<usize>,
    /// max_e |g_e − X_e|/X_e at the end of each frequency \[-\].
    pub residual: Vec<f64>,
    /// Whether each frequency converged to the tolerance.
    pub converged: Vec<bool>,
}

/// The quasi-linear forced response over a set of frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedResponse {
    /// Forward speed \[m/s\].
    pub speed: f64,
    /// The track input.
    pub input: TrackInput,
    /// Its amplitude \[m\].
    pub amplitude: f64,
    /// Angular frequencies ω \[rad/s\], in the order given (the order of the first sweep).
    pub omega: Vec<f64>,
    /// Output names: every DOF, then the extra outputs.
    pub outputs: Vec<String>,
    /// Output units.
    pub units: Vec<&'static str>,
    /// Names of the nonlinear elements.
    pub elements: Vec<String>,
    /// The sweep in the order of `omega`.
    pub forward: Sweep,
    /// The sweep in reverse order (stored in the order of `omega`), with `both_directions`.
    pub backward: Option<Sweep>,
    /// Frequencies where both sweeps converged to different element amplitudes (relative
    /// difference above max(1e-6, 1000·tolerance)): several steady states.
    pub multiple: Vec<bool>,
    /// The first failure (the frequency, why), or the cancellation; the results are kept.
    pub error: Option<CoreError>,
}

/// Scalings of the previous frequency's amplitudes tried as starting points, in order, until one
/// converges (the first is the previous solution itself).
const RESTARTS: [f64; 5] = [1.0, 0.3, 3.0, 0.1, 10.0];

/// Smallest element amplitude used for a describing function \[m\] or \[rad\].
const AMPLITUDE_FLOOR: f64 = 1e-12;

/// A nonlinear element and how the track input moves its coordinate.
struct Tracked {
    name: String,
    index: usize,
    row: Sparse,
    /// Index of the input point whose input is subtracted from the coordinate.
    relative: Option<usize>,
    /// Largest amplitude the element's describing function accepts \[m\]: a geometry table's
    /// lateral range (the excursion ±X must stay inside it); +∞ otherwise.
    max_amplitude: f64,
}

/// One evaluation of the quasi-linear system at given element amplitudes.
struct Eval {
    /// ln g(X).
    log_g: Vec<f64>,
    /// Output amplitudes (input amplitude included).
    response: Vec<C64>,
}

struct Solver<'a> {
    model: &'a CompiledModel,
    speed: f64,
    input: TrackInput,
    amplitude: f64,
    opts: &'a ForcedOptions,
    outputs: Vec<Output>,
    tracked: Vec<Tracked>,
}

fn check(opts: &ForcedOptions, speed: f64, amplitude: f64, omega: &[f64]) -> Result<()> {
    let pos = checks::positive;
    pos("speed", speed, "must be finite and > 0 [m/s]")?;
    pos("amplitude", amplitude, "must be finite and > 0 [m]")?;
    checks::iteration(opts.tolerance, opts.relaxation, opts.max_iterations)?;
    if omega.is_empty() {
        return Err(CoreError::InvalidArgument(
            "omega: give at least one angular frequency [rad/s]".into(),
        ));
    }
    for &w in omega {
        pos(
            "omega",
            w,
            "every angular frequency must be finite and > 0 [rad/s]",
        )?;
    }
    Ok(())
}

impl<'a> Solver<'a> {
    fn new(
        model: &'a CompiledModel,
        speed: f64,
        input: TrackInput,
        amplitude: f64,
        opts: &'a ForcedOptions,
    ) -> Self {
        let mut tracked = Vec::new();
        let mut wr_index = 0usize;
        for (index, (name, e)) in model.element_names.iter().zip(&model.elements).enumerate() {
            let (row, linear, wheel_rail) = match e {
                Resolved::Scalar { coordinate, law } => (coordinate, law.is_linear(), false),
                Resolved::WheelRail {
                    lateral, element, ..
                } => (lateral, element.is_linear(), true),
            };
            // Point order of the forced system: wheel/rail elements in model order for the
            // lateral inputs, the profile contacts in the order given for the profile.
            let relative = match input {
                TrackInput::Alignment if wheel_rail => Some(wr_index),
                TrackInput::Profile if !wheel_rail => {
                    opts.profile.iter().position(|c| c.element == *name)
                }
                _ => None,
            };
            if wheel_rail {
                wr_index += 1;
            }
            let max_amplitude = match e {
                Resolved::WheelRail { element, .. } => {
                    element.geometry.as_ref().map_or(f64::INFINITY, |g| {
                        let lo = g.y.first().copied().unwrap_or(0.0).abs();
                        let hi = g.y.last().copied().unwrap_or(0.0).abs();
                        lo.min(hi) * (1.0 - 1e-9)
                    })
                }
                Resolved::Scalar { .. } => f64::INFINITY,
            };
            if !linear {
                tracked.push(Tracked {
                    name: name.clone(),
                    index,
                    row: row.clone(),
                    relative,
                    max_amplitude,
                });
            }
        }
        let mut outputs: Vec<Output> = model
            .dof_names
            .iter()
            .map(|d| Output::Dof { name: d.clone() })
            .collect();
        if opts.outputs.is_empty() {
            outputs.extend(
                model
                    .element_names
                    .iter()
                    .map(|e| Output::Force { element: e.clone() }),
            );
        } else {
            outputs.extend(opts.outputs.iter().cloned());
        }
        Solver {
            model,
            speed,
            input,
            amplitude,
            opts,
            outputs,
            tracked,
        }
    }

    /// The sinusoidal linearisation with element amplitudes `x` at angular frequency `w`.
    fn linearization(&self, x: &[f64], w: f64) -> Linearization {
        let mut lin = self.opts.base.clone();
        lin.excitation = Excitation::Sinusoidal;
        lin.frequency = w;
        for (t, &xe) in self.tracked.iter().zip(x) {
            lin.elements.insert(
                t.name.clone(),
                Operating {
                    // An iterate beyond a geometry table is evaluated at the table's limit (a
                    // consistent amplitude beyond it is refused in `solve`).
                    amplitude: Some(xe.max(AMPLITUDE_FLOOR).min(t.max_amplitude)),
                    frequency: Some(w),
                },
            );
        }
        lin
    }

    fn system(&self, lin: &Linearization) -> Result<ForcedSystem> {
        ForcedSystem::new(
            self.model,
            lin,
            self.speed,
            &[self.input],
            &self.opts.profile,
            &self.outputs,
        )
    }

    /// The quasi-linear response at element amplitudes `x` and its element amplitudes g(x).
    fn evaluate(&self, w: f64, x: &[f64]) -> Result<Eval> {
        let sys = self.system(&self.linearization(x, w))?;
        let t = sys.transfer(&[w])?;
        let a = self.amplitude;
        let response: Vec<C64> = t.values.iter().map(|h| *h * a).collect();
        let delays = sys.delays();
        let log_g = self
            .tracked
            .iter()
            .map(|tr| {
                let mut z = tr
                    .row
                    .iter()
                    .fold(C64::new(0.0, 0.0), |s, &(i, c)| s + response[i] * c);
                if let Some(p) = tr.relative {
                    let tau = delays[0].get(p).copied().unwrap_or(0.0);
                    z -= C64::new((w * tau).cos(), -(w * tau).sin()) * a;
                }
                z.norm().max(AMPLITUDE_FLOOR).ln()
            })
            .collect();
        Ok(Eval { log_g, response })
    }

    /// The equivalent gains of every nonlinear element at amplitudes `x`, frequency `w`.
    fn gains(&self, x: &[f64], w: f64) -> Result<Vec<Vec<(&'static str, f64)>>> {
        let lin = self.linearization(x, w);
        let mut out = Vec::with_capacity(self.tracked.len());
        for (t, &xe) in self.tracked.iter().zip(x) {
            out.push(equivalent_quantities(
                &t.name,
                &self.model.elements[t.index],
                Excitation::Sinusoidal,
                xe.max(AMPLITUDE_FLOOR),
                w,
                &lin,
            )?);
        }
        Ok(out)
    }

    fn failed(&self, w: f64, why: impl std::fmt::Display) -> CoreError {
        CoreError::Stopped(format!(
            "quasi-linear forced response ({} amplitude {:.4e} m, speed {:.4} m/s) at {:.6} Hz: \
             {why}",
            self.input.name(),
            self.amplitude,
            self.speed,
            w / (2.0 * std::f64::consts::PI)
        ))
    }

    /// Solve one frequency from the starting amplitudes `x0`: (X, evaluation at X, systems
    /// solved, residual, converged, why it failed).
    fn solve(&self, w: f64, x0: &[f64], cancel: Option<&CancelToken>) -> Result<Point> {
        let ne = self.tracked.len();
        let mut u: Vec<f64> = x0.iter().map(|x| x.max(AMPLITUDE_FLOOR).ln()).collect();
        let ex = |u: &[f64]| u.iter().map(|v| v.exp()).collect::<Vec<f64>>();
        let mut e = self.evaluate(w, &ex(&u))?;
        let mut solves = 1;
        let resid = |u: &[f64], e: &Eval| -> Vec<f64> {
            u.iter().zip(&e.log_g).map(|(a, b)| a - b).collect()
        };
        let norm = |r: &[f64]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // max_e |g_e − X_e|/X_e from r = ln X − ln g.
        let rel = |r: &[f64]| {
            r.iter()
                .fold(0.0f64, |m, v| m.max(((-v).exp() - 1.0).abs()))
        };
        let mut r = resid(&u, &e);
        let mut relax = self.opts.relaxation;
        let mut last_change = f64::INFINITY;
        let mut why = String::new();
        if ne == 0 {
            return Ok(Point {
                x: Vec::new(),
                eval: e,
                solves,
                residual: 0.0,
                converged: true,
                why,
            });
        }
        for _ in 0..self.opts.max_iterations {
            if rel(&r) < self.opts.tolerance {
                let x = ex(&u);
                let beyond = self
                    .tracked
                    .iter()
                    .zip(&x)
                    .find(|(t, x)| **x > t.max_amplitude);
                let (converged, why) = match beyond {
                    None => (true, why),
                    Some((t, x)) => (
                        false,
                        format!(
                            "the amplitude of {} relative to the track, {x:.4e} m, exceeds its \
                             geometry table's range ({:.4e} m): flange contact beyond the table",
                            t.name, t.max_amplitude
                        ),
                    ),
                };
                return Ok(Point {
                    x,
                    eval: e,
                    solves,
                    residual: rel(&r),
                    converged,
                    why,
                });
            }
            if should_stop(cancel) {
                return Err(CoreError::Cancelled { completed: 0 });
            }
            let mut stepped = false;
            if self.opts.method == ForcedMethod::Newton {
                // Forward-difference Jacobian of r(u).
                let h = 1e-7;
                let mut jac = nalgebra::DMatrix::<f64>::zeros(ne, ne);
                for k in 0..ne {
                    let mut uk = u.clone();
                    uk[k] += h;
                    let ek = self.evaluate(w, &ex(&uk))?;
                    solves += 1;
                    for (i, (a, b)) in resid(&uk, &ek).iter().zip(&r).enumerate() {
                        jac[(i, k)] = (a - b) / h;
                    }
                }
                let rhs = nalgebra::DVector::from_iterator(ne, r.iter().map(|v| -v));
                if let Some(mut d) = jac.lu().solve(&rhs) {
                    let big = d.amax();
                    if big.is_finite() {
                        if big > 2.0 {
                            d *= 2.0 / big;
                        }
                        let n0 = norm(&r);
                        let mut lam = 1.0;
                        for _ in 0..6 {
                            let un: Vec<f64> =
                                u.iter().zip(d.iter()).map(|(a, b)| a + lam * b).collect();
                            match self.evaluate(w, &ex(&un)) {
                                Ok(en) => {
                                    solves += 1;
                                    let rn = resid(&un, &en);
                                    if norm(&rn) < n0 {
                                        u = un;
                                        e = en;
                                        r = rn;
                                        stepped = true;
                                        break;
                                    }
                                }
                                Err(err @ CoreError::Cancelled { .. }) => return Err(err),
                                Err(_) => solves += 1,
                            }
                            lam *= 0.5;
                        }
                    }
                }
                if !stepped {
                    why = "Newton's step did not reduce the residual (a singular or \
                           ill-conditioned Jacobian: no consistent amplitude nearby?)"
                        .into();
                }
            }
            if !stepped {
                // The relaxed fixed point in ln X.
                let change = norm(&r);
                if change >= last_change {
                    relax = (relax * 0.5).max(1.0 / 64.0);
                }
                last_change = change;
                u = u.iter().zip(&r).map(|(a, b)| a - relax * b).collect();
                e = self.evaluate(w, &ex(&u))?;
                solves += 1;
                r = resid(&u, &e);
            }
        }
        let res = rel(&r);
        let converged = res < self.opts.tolerance;
        if !converged {
            why = format!(
                "the element amplitudes did not become consistent in {} iterations (residual \
                 {res:.3e}, tolerance {:.1e}){}{}",
                self.opts.max_iterations,
                self.opts.tolerance,
                if why.is_empty() { "" } else { "; " },
                why
            );
        }
        Ok(Point {
            x: ex(&u),
            eval: e,
            solves,
            residual: res,
            converged,
            why,
        })
    }

    /// Sweep the frequencies `order` (indices into `omega`) from the amplitudes `x0`, storing
    /// into a sweep in the order of `omega`. Returns the sweep, the last converged amplitudes, the
    /// first failure and whether it was cancelled (with the frequencies done).
    fn sweep(
        &self,
        omega: &[f64],
        order: &[usize],
        x0: &[f64],
        cancel: Option<&CancelToken>,
    ) -> Result<SweepOutcome> {
        let (nf, ne, no) = (omega.len(), self.tracked.len(), self.outputs.len());
        let mut s = Sweep {
            response: vec![C64::new(0.0, 0.0); nf * no],
            element_amplitudes: vec![0.0; nf * ne],
            gains: vec![Vec::new(); nf * ne],
            iterations: vec![0; nf],
            residual: vec![f64::NAN; nf],
            converged: vec![false; nf],
        };
        let mut start = x0.to_vec();
        let mut first_error = None;
        for (done, &f) in order.iter().enumerate() {
            if should_stop(cancel) {
                return Ok((s, start, first_error, Some(done)));
            }
            let w = omega[f];
            // From the previous solution; where that fails (past a fold of the branch the nearest
            // solution is far: a jump), from the previous solution scaled down and up.
            let mut outcome = None;
            let mut last_err = None;
            let mut total = 0;
            for scale in RESTARTS {
                let x0: Vec<f64> = start.iter().map(|x| x * scale).collect();
                match self.solve(w, &x0, cancel) {
                    Ok(p) => {
                        total += p.solves;
                        let done_here = p.converged;
                        if outcome.is_none() || done_here {
                            outcome = Some(p);
                        }
                        if done_here {
                            break;
                        }
                    }
                    Err(CoreError::Cancelled { .. }) => {
                        return Ok((s, start, first_error, Some(done)))
                    }
                    Err(e) => last_err = Some(e),
                }
            }
            let Some(p) = outcome else {
                // An element driven outside its law's range, a singular dynamic stiffness: this
                // frequency fails, the sweep goes on.
                if let Some(e) = last_err {
                    first_error.get_or_insert_with(|| self.failed(w, &e));
                }
                continue;
            };
            s.response[f * no..(f + 1) * no].copy_from_slice(&p.eval.response);
            s.element_amplitudes[f * ne..(f + 1) * ne].copy_from_slice(&p.x);
            for (e, g) in self.gains(&p.x, w)?.into_iter().enumerate() {
                s.gains[f * ne + e] = g;
            }
            s.iterations[f] = total;
            s.residual[f] = p.residual;
            s.converged[f] = p.converged;
            if p.converged {
                start = p.x;
            } else {
                first_error.get_or_insert_with(|| self.failed(w, &p.why));
            }
        }
        Ok((s, start, first_error, None))
    }
}

/// A sweep, the last converged amplitudes, the first failure, and the frequencies done when it
/// was cancelled.
type SweepOutcome = (Sweep, Vec<f64>, Option<CoreError>, Option<usize>);

/// One frequency's solution.
struct Point {
    x: Vec<f64>,
    eval: Eval,
    solves: usize,
    residual: f64,
    converged: bool,
    why: String,
}

/// The quasi-linear forced response of `model` at forward speed `speed` \[m/s\] to the track
/// input `input` of amplitude `amplitude` \[m\] (a·cos ωt at the leading wheelset, every other
/// wheelset at its delay) at the angular frequencies `omega` \[rad/s\] (> 0, solved in the order
/// given); see the module documentation. Interruptible through `cancel` or the thread's ambient
/// token.
///
/// # Errors
/// `InvalidInput`/`InvalidArgument` for bad options, frequencies, inputs or outputs, and the
/// linearisation's errors at the starting amplitudes. Non-convergence at some frequencies and a
/// cancellation are not errors: the result comes back with the per-frequency flags and the
/// reason in [`ForcedResponse::error`].
pub fn quasi_linear_response(
    model: &CompiledModel,
    speed: f64,
    input: TrackInput,
    amplitude: f64,
    omega: &[f64],
    options: &ForcedOptions,
    cancel: Option<&CancelToken>,
) -> Result<ForcedResponse> {
    check(options, speed, amplitude, omega)?;
    let s = Solver::new(model, speed, input, amplitude, options);
    let base = &options.base;
    let mut x0 = Vec::with_capacity(s.tracked.len());
    for t in &s.tracked {
        let op = base.elements.get(&t.name).copied().unwrap_or_default();
        let x = op.amplitude.unwrap_or(base.amplitude);
        if !(x.is_finite() && x > 0.0) {
            return Err(CoreError::InvalidArgument(format!(
                "linearization: the starting amplitude {x} of {} must be finite and > 0 [m]",
                t.name
            )));
        }
        x0.push(x);
    }
    // Bad outputs, inputs or contacts are errors of the call, found before the sweep.
    let sys = s.system(&s.linearization(&x0, omega[0]))?;
    let outputs = sys.output_names();
    let units = sys.transfer(&[omega[0]])?.units;
    let order: Vec<usize> = (0..omega.len()).collect();
    let (forward, last, mut error, cancelled) = s.sweep(omega, &order, &x0, cancel)?;
    let mut backward = None;
    let mut multiple = vec![false; omega.len()];
    if let Some(done) = cancelled {
        error = Some(CoreError::Cancelled { completed: done });
    } else if options.both_directions {
        let rev: Vec<usize> = order.iter().rev().copied().collect();
        let (b, _, err_b, cancelled_b) = s.sweep(omega, &rev, &last, cancel)?;
        if let Some(done) = cancelled_b {
            error = Some(CoreError::Cancelled {
                completed: omega.len() + done,
            });
        } else if error.is_none() {
            error = err_b;
        }
        let ne = s.tracked.len();
        let limit = (1e3 * options.tolerance).max(1e-6);
        for (f, m) in multiple.iter_mut().enumerate() {
            if forward.converged[f] && b.converged[f] {
                let xa = &forward.element_amplitudes[f * ne..(f + 1) * ne];
                let xb = &b.element_amplitudes[f * ne..(f + 1) * ne];
                *m = xa
                    .iter()
                    .zip(xb)
                    .any(|(a, b)| (a - b).abs() > limit * a.abs().max(b.abs()));
            }
        }
        backward = Some(b);
    }
    Ok(ForcedResponse {
        speed,
        input,
        amplitude,
        omega: omega.to_vec(),
        outputs,
        units,
        elements: s.tracked.iter().map(|t| t.name.clone()).collect(),
        forward,
        backward,
        multiple,
        error,
    })
}

#[cfg(test)]
mod tests;
