//! Exact periodic orbits of the nonlinear model: shooting, pseudo-arclength continuation in a
//! parameter (the speed), Floquet multipliers, folds and period doublings.
//!
//! **Shooting.** An orbit of period T through x₀ satisfies φ_T(x₀; p) − x₀ = 0, with φ the flow
//! of the fixed-step integrator ([`crate::integrate`], classical RK4 with N steps of h = T/N, so
//! the discrete flow is smooth in T). A phase condition ℓ·x₀ = 0 picks one point of the orbit
//! (by default: the reference coordinate's velocity is zero, i.e. x₀ lies at an extreme of the
//! reference coordinate). The unknowns are z = (x₀, T, p); the Jacobian is
//!
//! ```text
//!   [ M − I   f(φ_T)   ∂φ/∂p ]
//!   [ ℓᵀ      0        0     ]
//!   [ τᵀ (arclength row)     ]
//! ```
//!
//! with the monodromy matrix M = ∂φ_T/∂x₀ and ∂φ/∂p by central finite differences of the flow
//! (2·dim + 2 integrations per Newton iteration) and ∂φ_T/∂T = f(φ_T).
//!
//! **Continuation.** Pseudo-arclength in scaled unknowns u = z/w (w the sizes of the first orbit's
//! state, period and parameter): predictor u + Δs·τ along the unit tangent τ (the null vector of
//! the first two block rows, its sign kept from one point to the next), Newton corrector with the
//! arclength condition τ·(u − u_k) = Δs; Δs halves after a failed corrector and grows after easy
//! ones. Folds (a multiplier through +1, where the branch turns back in p) are located where
//! dp/ds changes sign, at the interpolated zero of dp/ds (not on a vertical stretch, |dp/ds|
//! below [`VERTICAL`] at both ends: a neutral family at one speed, where its sign is noise);
//! period doublings (a multiplier through −1) where Π(1 + μ_i) over the non-trivial multipliers
//! changes sign, by linear interpolation.
//! Both are regular points of the arclength parametrisation, so the branch is followed through a
//! fold onto its unstable part. Where the branch passes the equilibrium at a Hopf point and comes
//! back (x₀ through zero: the same cycles half a period on) p is extreme too; such a sign change,
//! with the amplitude at a small minimum there ([`HOPF_TURN`]), is not reported as a fold.
//!
//! **Floquet multipliers** are the eigenvalues of M at the converged orbit; the trivial one (the
//! flow direction, μ = 1) is the one nearest 1. An orbit is stable when every other multiplier
//! lies inside the unit circle.
//!
//! **Stick/slip friction** (issue 17; option (a) of the two the issue allowed: finite differences
//! on the event-located flow, not variational equations with saltation matrices). The flow map
//! of an integrator that locates its switches is continuous and piecewise smooth in x₀, T and p,
//! and smooth on each piece when every switch time is found by root finding rather than taken at
//! a step end: a perturbation then moves the switch times smoothly and the central differences
//! see the derivative of one piece, which is the monodromy with its saltation terms included
//! (the differences build them instead of a formula). Chosen because the simulator already has
//! that event location (Illinois regula falsi inside the step, to 1e-13 of the step, each trial
//! an RK4 sub-step from the step's start; [`crate::integrate`]) and because one code path then
//! serves the smooth models, the rigid sliders and the Jenkins elements alike, where saltation
//! matrices would need the switching surfaces of every element kind written out a second time.
//!
//! * **Rigid sliders** (located events): the flow is RK4 with event-exact switching
//!   ([`Method::Rk4Events`]). Its discrete state at the start is set from x₀: a slider slips in
//!   the direction of its relative velocity, or sticks when that is below [`STUCK_BELOW`] (its
//!   velocity then projected onto the stuck constraint in the mass metric, the one-sided limit
//!   of the short slip a small velocity perturbation would make). Validated on the belt-driven
//!   stick-slip oscillator against its closed-form cycle (period and amplitude to 1e-6, the
//!   non-trivial multiplier 0 to 1e-6; test `stick_slip_cycle_of_the_belt_oscillator_…`).
//! * **Jenkins elements** (a spring in series with a slider, as every friction joint of the
//!   freight-car presets): no event; the force clamp(k_s·(d − z), ±F) is continuous and the
//!   slider position z is committed after each step, as the simulator does. Their positions z
//!   are memory the orbit carries, so they join the shooting unknowns: the state is
//!   \[q, q̇, z\] ([`ModelFlow`]), sized like the configuration in the arclength metric, and
//!   ∂φ_T/∂T is taken by central differences in T (z has no rate in closed form). The flow is
//!   continuous and piecewise smooth with kinks where a stage of a step passes the clamp's
//!   corner; the differences (of 1e-6 of the sizes) straddle one rarely, so Newton converges,
//!   but the multipliers carry the O(h) error of the step-end commit, not round-off.
//!   Where that is not so: the 5 DOF freight car's flange-bounded cycles (its table's flange
//!   segment of 1.16e9 N/m, five Jenkins joints). There the settled motion of the fixed-step flow
//!   is a band of width proportional to h (periodic in the limit h → 0), and below the band's
//!   scale the one-period map expands perturbations about tenfold per period at every h, so the
//!   difference Jacobian describes nothing Newton can use and the shooting diverges
//!   (docs/validation/limit_cycles.md; the studies `study_5dof_flange_*` and the test
//!   `flange_bounded_motion_of_the_5dof_car_expands_about_tenfold_per_period`). Located table
//!   nodes and Jenkins transitions would be needed there.
//!
//! **Zero and conserved multipliers.** A stuck phase forgets the state's past: a slider stuck
//! over part of the orbit contributes multipliers 0 (the belt oscillator's monodromy has rank
//! one), which needs nothing special (M − I stays invertible; stability and the period-doubling
//! test Π(1 + μ) see them as any multiplier inside the circle). A Jenkins element stuck over the
//! whole orbit (a friction-locked joint) is the opposite case: its z is conserved, any value of
//! it gives an orbit, its row of M − I vanishes and the shooting Jacobian is singular. Such a
//! memory state (bit for bit unchanged by the flow) is held at its value instead (row e_i,
//! residual 0), its multiplier is the exact 1 of a conserved quantity, reported after the others
//! and left out of the trivial multiplier, `floquet_max` and the stability flag. The guess for
//! z is the position after one period from the quasi-linear guess with every slider relaxed
//! (z = 0), so a joint that never slips stays centred ([`ModelFlow::complete_guess`]).
//!
//! Smooth flows (no friction elements) take exactly the path they took before: f(φ_T) for the
//! period column, plain RK4.

use super::modal::{eigen_dense, C64};
use super::quasilinear::should_stop;
use crate::analysis::simulate::ModelSystem;
use crate::cancel::CancelToken;
use crate::error::{CoreError, Result};
use crate::integrate::{Discard, FixedStep, Integrator, Method, Sample, SwitchedSystem};
use crate::model::compile::{CompiledModel, Sparse};
use nalgebra::{DMatrix, DVector};

/// A callback receiving the state at every step of a flow.
pub type Sampler<'a> = &'a mut dyn FnMut(&[f64]);

/// An autonomous flow depending on one parameter, as the shooting method sees it.
pub trait ParametricFlow {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Integrate `x` over a time `period` \[s\] at parameter `p` in `steps` fixed steps, calling
    /// `sample(x)` at every step when given.
    fn flow(
        &self,
        p: f64,
        x: &mut [f64],
        period: f64,
        steps: usize,
        cancel: &CancelToken,
        sample: Option<Sampler<'_>>,
    ) -> Result<()>;
    /// ẋ = f(x; p).
    fn rhs(&self, p: f64, x: &[f64], dx: &mut [f64]) -> Result<()>;
    /// Whether the flow is smooth (no stick/slip). A non-smooth flow gets ∂φ_T/∂T by central
    /// differences of the flow in T instead of f(φ_T) (which a memory state such as a Jenkins
    /// slider position has no closed form for), and its memory states that did not move over
    /// an orbit are held fixed (see the module documentation).
    fn smooth(&self) -> bool {
        true
    }
    /// How the states are laid out for scaling: (configuration states, velocity states); the
    /// rest are memory states, sized like the configuration. `None`: one size for all states
    /// unless dim is even, then the first half configuration, the second velocities.
    fn layout(&self) -> Option<(usize, usize)> {
        None
    }
    /// The first states of `dim` that are memory states of the friction elements (positions
    /// that stay put while the element sticks): the index range.
    fn memory_states(&self) -> std::ops::Range<usize> {
        self.dim()..self.dim()
    }
}

/// A [`ParametricFlow`] from a function building a [`SwitchedSystem`] at each parameter value:
/// RK4 for a system without events, RK4 with event-exact switching ([`Method::Rk4Events`]) for
/// one with located events (stick/slip). A system with events must set its discrete state from
/// the state it starts at (its [`SwitchedSystem::end_step`] inspection at the start of a run).
pub struct SystemFlow<F> {
    build: F,
    dim: usize,
    events: bool,
}

impl<S: SwitchedSystem, F: Fn(f64) -> Result<S>> SystemFlow<F> {
    /// The flow of the systems `build(p)`; `p0` is a parameter value to check them at.
    ///
    /// # Errors
    /// `build`'s error.
    pub fn new(build: F, p0: f64) -> Result<Self> {
        let s = build(p0)?;
        Ok(SystemFlow {
            dim: s.dim(),
            events: s.event_count() > 0,
            build,
        })
    }
}

impl<S: SwitchedSystem, F: Fn(f64) -> Result<S>> ParametricFlow for SystemFlow<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn flow(
        &self,
        p: f64,
        x: &mut [f64],
        period: f64,
        steps: usize,
        cancel: &CancelToken,
        sample: Option<Sampler<'_>>,
    ) -> Result<()> {
        let mut s = (self.build)(p)?;
        let method = if self.events {
            Method::Rk4Events
        } else {
            Method::Rk4
        };
        let settings = FixedStep::new(method, period / steps as f64)?;
        let mut it = Integrator::new(settings, &s)?;
        match sample {
            Some(f) => {
                let mut obs = |kind: Sample, _t: f64, y: &[f64], _s: &S| {
                    if kind != Sample::Start {
                        f(y);
                    }
                };
                it.run(&mut s, 0.0, x, steps, cancel, &mut obs)?;
            }
            None => {
                it.run(&mut s, 0.0, x, steps, cancel, &mut Discard)?;
            }
        }
        Ok(())
    }

    fn rhs(&self, p: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        let s = (self.build)(p)?;
        s.rhs(0.0, x, dx);
        Ok(())
    }

    fn smooth(&self) -> bool {
        !self.events
    }
}

/// A compiled model at speed p as a [`ParametricFlow`]; force-law failures (a displacement
/// beyond a geometry table) become errors.
///
/// The state is \[q, q̇, z\]: the model's DOFs and their rates, then the slider positions z of
/// its Jenkins elements (element order), the memory the flow carries from one period to the
/// next. Without friction elements it is \[q, q̇\] and the flow is RK4 as before; with rigid
/// sliders it is RK4 with event-exact switching, the sliders' stick/slip state at the start set
/// from q̇ ([`ModelSystem::start_sliders_from`], stuck below [`STUCK_BELOW`]).
pub struct ModelFlow<'a> {
    model: &'a CompiledModel,
    jenkins: usize,
    sliders: usize,
}

/// A rigid slider whose relative velocity at the start of a shooting flow is below this in
/// magnitude \[m/s\] or \[rad/s\] starts stuck (its velocity projected onto the constraint):
/// above the finite-difference perturbations of the velocities, far below a slipping orbit's.
pub const STUCK_BELOW: f64 = 1e-7;

impl<'a> ModelFlow<'a> {
    /// The model's flow.
    ///
    /// # Errors
    /// The model's own errors (a singular mass matrix).
    pub fn new(model: &'a CompiledModel) -> Result<Self> {
        let s = ModelSystem::new(model, 1.0, Vec::new())?;
        Ok(ModelFlow {
            model,
            jenkins: s.jenkins_count(),
            sliders: s.slider_count(),
        })
    }

    /// Number of Jenkins memory states (after \[q, q̇\]).
    pub fn memory_count(&self) -> usize {
        self.jenkins
    }

    fn check(system: &ModelSystem<'_>) -> Result<()> {
        match system.take_error() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// A full shooting state from \[q, q̇\] (a quasi-linear guess): the Jenkins positions found
    /// by running one period T \[s\] from \[q, q̇\] with every slider relaxed (z = 0), which
    /// leaves each element that slipped over that period at a position consistent with the
    /// motion and the others at rest.
    ///
    /// # Errors
    /// The flow's errors.
    pub fn complete_guess(
        &self,
        p: f64,
        x0: &[f64],
        period: f64,
        steps: usize,
        cancel: &CancelToken,
    ) -> Result<Vec<f64>> {
        let n2 = 2 * self.model.n();
        let mut x = x0[..n2].to_vec();
        x.resize(n2 + self.jenkins, 0.0);
        if self.jenkins == 0 {
            return Ok(x);
        }
        let mut run = x.clone();
        self.flow(p, &mut run, period, steps, cancel, None)?;
        x[n2..].copy_from_slice(&run[n2..]);
        Ok(x)
    }
}

impl ParametricFlow for ModelFlow<'_> {
    fn dim(&self) -> usize {
        2 * self.model.n() + self.jenkins
    }

    fn flow(
        &self,
        p: f64,
        x: &mut [f64],
        period: f64,
        steps: usize,
        cancel: &CancelToken,
        sample: Option<Sampler<'_>>,
    ) -> Result<()> {
        let n2 = 2 * self.model.n();
        let mut s = ModelSystem::new(self.model, p, Vec::new())?;
        let (y, z) = x.split_at_mut(n2);
        if self.jenkins > 0 {
            s.set_jenkins_positions(z);
        }
        if self.sliders > 0 {
            s.start_sliders_from(y, STUCK_BELOW);
        }
        let method = if self.sliders > 0 {
            Method::Rk4Events
        } else {
            Method::Rk4
        };
        let settings = FixedStep::new(method, period / steps as f64)?;
        let mut it = Integrator::new(settings, &s)?;
        let outcome = match sample {
            Some(f) => {
                let mut obs = |kind: Sample, _t: f64, y: &[f64], _s: &ModelSystem<'_>| {
                    if kind != Sample::Start {
                        f(y);
                    }
                };
                it.run(&mut s, 0.0, y, steps, cancel, &mut obs)
            }
            None => it.run(&mut s, 0.0, y, steps, cancel, &mut Discard),
        };
        if self.jenkins > 0 {
            s.jenkins_positions(z);
        }
        Self::check(&s)?;
        outcome.map(|_| ())
    }

    fn rhs(&self, p: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        let n2 = 2 * self.model.n();
        let mut s = ModelSystem::new(self.model, p, Vec::new())?;
        if self.jenkins > 0 {
            s.set_jenkins_positions(&x[n2..]);
        }
        s.rhs(0.0, &x[..n2], &mut dx[..n2]);
        // The slider positions' rates have no closed form here (the flow is not smooth then).
        dx[n2..].iter_mut().for_each(|v| *v = f64::NAN);
        Self::check(&s)
    }

    fn smooth(&self) -> bool {
        self.jenkins == 0 && self.sliders == 0
    }

    fn layout(&self) -> Option<(usize, usize)> {
        Some((self.model.n(), self.model.n()))
    }

    fn memory_states(&self) -> std::ops::Range<usize> {
        let n2 = 2 * self.model.n();
        n2..n2 + self.jenkins
    }
}

/// Options of the shooting and the continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOptions {
    /// RK4 steps per period N.
    pub steps_per_period: usize,
    /// Newton tolerance on the scaled residual and correction \[-\].
    pub tolerance: f64,
    /// Newton iterations per point.
    pub max_newton: usize,
    /// Relative finite-difference step of the Jacobian \[-\] (of the unknowns' sizes).
    pub fd_step: f64,
    /// Initial arclength step in scaled unknowns \[-\].
    pub step: f64,
    /// Smallest arclength step before the branch stops \[-\].
    pub step_min: f64,
    /// Largest arclength step \[-\].
    pub step_max: f64,
    /// Number of points to compute (the first included).
    pub max_points: usize,
    /// The branch stops when the parameter leaves \[param_min, param_max\].
    pub param_min: f64,
    /// Upper end of the parameter range.
    pub param_max: f64,
    /// Initial direction of the parameter: +1 increasing, −1 decreasing.
    pub direction: f64,
    /// Size of the parameter in the arclength metric (`None`: its starting value).
    pub parameter_scale: Option<f64>,
    /// Largest Newton correction in scaled unknowns; a longer one is shortened (damped Newton).
    pub max_correction: f64,
}

impl Default for PeriodicOptions {
    fn default() -> Self {
        PeriodicOptions {
            steps_per_period: 1000,
            tolerance: 1e-10,
            max_newton: 20,
            fd_step: 1e-6,
            step: 0.05,
            step_min: 1e-4,
            step_max: 0.2,
            max_points: 100,
            param_min: f64::NEG_INFINITY,
            param_max: f64::INFINITY,
            direction: -1.0,
            parameter_scale: None,
            max_correction: 0.25,
        }
    }
}

/// Multipliers within this of the unit circle count as neutral, not stable (a linear family of
/// orbits, as inside a dead band, has a second multiplier 1 up to the finite differences).
pub const NEUTRAL: f64 = 1e-6;

/// [`NEUTRAL`] for flows with friction (Jenkins elements): their multipliers carry the error of
/// the step-end commit of the slider positions and of differences that may straddle a kink of
/// the flow, so a neutral family (a friction-locked car's linear cycles) scatters about 1 by more
/// than round-off.
pub const NEUTRAL_NONSMOOTH: f64 = 1e-3;

/// A branch whose parameter moves by less than this over an arclength step (|dp/ds| in scaled
/// unknowns at both ends) is vertical there, a neutral family of cycles at one parameter value;
/// sign changes of dp/ds on it are noise, not folds.
pub const VERTICAL: f64 = 1e-4;

/// A sign change of dp/ds between two orbits whose smaller amplitude is below this fraction of the
/// branch's largest and is a local minimum of the amplitude is the branch turning back through a
/// Hopf point (the cycles shrinking onto the equilibrium and growing again, half a period out of
/// phase), not a fold \[-\].
pub const HOPF_TURN: f64 = 0.1;

/// One periodic orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// Parameter value p (the speed \[m/s\] for a model).
    pub parameter: f64,
    /// Period T \[s\].
    pub period: f64,
    /// A point x₀ of the orbit (on the phase condition).
    pub initial_state: Vec<f64>,
    /// Half the peak-to-peak excursion of the reference functional over the orbit \[m\].
    pub amplitude: f64,
    /// Floquet multipliers (eigenvalues of the monodromy matrix), the trivial one included.
    pub multipliers: Vec<C64>,
    /// Index of the trivial multiplier in `multipliers`.
    pub trivial: usize,
    /// Largest modulus of the non-trivial multipliers \[-\].
    pub floquet_max: f64,
    /// Whether every non-trivial multiplier lies inside the unit circle (by more than
    /// [`NEUTRAL`], or [`NEUTRAL_NONSMOOTH`] for a flow with friction).
    pub stable: bool,
    /// Newton iterations this point took.
    pub newton_iterations: usize,
}

impl PeriodicOrbit {
    /// Angular frequency 2π/T \[rad/s\].
    pub fn frequency(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.period
    }
}

/// A located bifurcation of the branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bifurcation {
    /// Parameter value \[m/s\] for a model.
    pub parameter: f64,
    /// Amplitude there (interpolated) \[m\].
    pub amplitude: f64,
    /// Index of the branch point after which it lies.
    pub after: usize,
}

/// A branch of periodic orbits.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicBranch {
    /// The orbits in continuation order.
    pub points: Vec<PeriodicOrbit>,
    /// Folds (a multiplier through +1).
    pub folds: Vec<Bifurcation>,
    /// Period doublings (a multiplier through −1).
    pub period_doublings: Vec<Bifurcation>,
    /// Why the branch stopped early, if it did (the points found are kept).
    pub error: Option<CoreError>,
}

/// The shooting problem: flow, phase functional, reference functional, options.
pub struct Shooting<'a, F: ParametricFlow> {
    flow: &'a F,
    phase: Vec<f64>,
    reference: Vec<f64>,
    opts: PeriodicOptions,
    cancel: CancelToken,
}

/// Newton's outcome: the unknowns, the Jacobian (first d+1 rows) at the solution, iterations.
struct Solved {
    z: Vec<f64>,
    jac: DMatrix<f64>,
    /// Memory states held fixed (stuck throughout the orbit).
    locked: Vec<usize>,
    iterations: usize,
}

fn stopped(p: f64, why: impl std::fmt::Display) -> CoreError {
    CoreError::Stopped(format!(
        "periodic-orbit continuation at parameter {p:.6}: {why}"
    ))
}

impl<'a, F: ParametricFlow> Shooting<'a, F> {
    /// A shooting problem on `flow` with phase condition `phase`·x₀ = 0 and amplitude measured on
    /// `reference`·x (both of length dim).
    ///
    /// # Errors
    /// `InvalidInput` for bad options or functional lengths.
    pub fn new(
        flow: &'a F,
        phase: Vec<f64>,
        reference: Vec<f64>,
        opts: PeriodicOptions,
        cancel: Option<&CancelToken>,
    ) -> Result<Self> {
        let d = flow.dim();
        if phase.len() != d || reference.len() != d || phase.iter().all(|c| *c == 0.0) {
            return Err(CoreError::InvalidInput {
                name: "phase",
                value: phase.len() as f64,
                reason: "the phase and reference functionals need one nonzero entry per state",
            });
        }
        for (name, v) in [
            ("tolerance", opts.tolerance),
            ("fd_step", opts.fd_step),
            ("step", opts.step),
            ("step_min", opts.step_min),
            ("step_max", opts.step_max),
            ("max_correction", opts.max_correction),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::InvalidInput {
                    name,
                    value: v,
                    reason: "must be finite and > 0",
                });
            }
        }
        if opts.steps_per_period < 8 || opts.max_newton == 0 || opts.max_points == 0 {
            return Err(CoreError::InvalidInput {
                name: "steps_per_period",
                value: opts.steps_per_period as f64,
                reason: "needs steps_per_period >= 8, max_newton >= 1 and max_points >= 1",
            });
        }
        Ok(Shooting {
            flow,
            phase,
            reference,
            opts,
            cancel: cancel
                .cloned()
                .unwrap_or_else(|| crate::cancel::ambient().unwrap_or_default()),
        })
    }

    fn d(&self) -> usize {
        self.flow.dim()
    }

    fn flow_end(&self, x0: &[f64], period: f64, p: f64) -> Result<Vec<f64>> {
        if should_stop(Some(&self.cancel)) {
            return Err(CoreError::Cancelled { completed: 0 });
        }
        let mut x = x0.to_vec();
        self.flow.flow(
            p,
            &mut x,
            period,
            self.opts.steps_per_period,
            &self.cancel,
            None,
        )?;
        Ok(x)
    }

    /// Residual R = φ_T(x₀) − x₀ and the Jacobian rows \[M − I, f(φ), ∂φ/∂p; ℓ, 0, 0\] at z,
    /// the finite-difference steps scaled by `w`.
    /// Also returns the memory states held fixed (see below).
    fn residual_jacobian(
        &self,
        z: &[f64],
        w: &[f64],
    ) -> Result<(Vec<f64>, DMatrix<f64>, Vec<usize>)> {
        let d = self.d();
        let (x0, period, p) = (&z[..d], z[d], z[d + 1]);
        let end = self.flow_end(x0, period, p)?;
        let r: Vec<f64> = end.iter().zip(x0).map(|(a, b)| a - b).collect();
        let mut jac = DMatrix::zeros(d + 1, d + 2);
        let mut xp = x0.to_vec();
        for j in 0..d {
            let h = self.opts.fd_step * w[j];
            xp[j] = x0[j] + h;
            let plus = self.flow_end(&xp, period, p)?;
            xp[j] = x0[j] - h;
            let minus = self.flow_end(&xp, period, p)?;
            xp[j] = x0[j];
            for i in 0..d {
                jac[(i, j)] = (plus[i] - minus[i]) / (2.0 * h) - if i == j { 1.0 } else { 0.0 };
            }
        }
        let mut f = vec![0.0; d];
        if self.flow.smooth() {
            self.flow.rhs(p, &end, &mut f)?;
        } else {
            // ∂φ_T/∂T by central differences in T (the N steps stretch with it).
            let ht = self.opts.fd_step * w[d];
            let plus = self.flow_end(x0, period + ht, p)?;
            let minus = self.flow_end(x0, period - ht, p)?;
            for i in 0..d {
                f[i] = (plus[i] - minus[i]) / (2.0 * ht);
            }
        }
        let hp = self.opts.fd_step * w[d + 1];
        let plus = self.flow_end(x0, period, p + hp)?;
        let minus = self.flow_end(x0, period, p - hp)?;
        for i in 0..d {
            jac[(i, d)] = f[i];
            jac[(i, d + 1)] = (plus[i] - minus[i]) / (2.0 * hp);
        }
        for j in 0..d {
            jac[(d, j)] = self.phase[j];
        }
        // A memory state that did not move over the orbit (a friction element stuck throughout)
        // is conserved by the flow: its row of M − I vanishes, and any value of it gives an
        // orbit (a neutral family). It is held at its present value instead: row e_i, residual 0.
        let locked = self.locked(x0, &end);
        for &i in &locked {
            for j in 0..d + 2 {
                jac[(i, j)] = if i == j { 1.0 } else { 0.0 };
            }
        }
        Ok((r, jac, locked))
    }

    /// The memory states whose value the flow from `x0` left bit for bit unchanged at `end`.
    fn locked(&self, x0: &[f64], end: &[f64]) -> Vec<usize> {
        self.flow
            .memory_states()
            .filter(|&i| end[i].to_bits() == x0[i].to_bits())
            .collect()
    }

    /// Newton on \[R; ℓ·x₀; extra(z)\] where `extra` is either p = p_fixed (None) or the arclength
    /// condition τ·(z − z_k)/w = Δs.
    fn newton(
        &self,
        mut z: Vec<f64>,
        w: &[f64],
        arclength: Option<(&[f64], &[f64], f64)>,
    ) -> Result<Solved> {
        let d = self.d();
        let p_fixed = z[d + 1];
        let tol = self.opts.tolerance;
        let mut history: Vec<(f64, f64)> = Vec::new();
        for it in 1..=self.opts.max_newton {
            let (r, jac, _) = self.residual_jacobian(&z, w)?;
            let mut full = DMatrix::zeros(d + 2, d + 2);
            full.view_mut((0, 0), (d + 1, d + 2)).copy_from(&jac);
            let mut rhs = DVector::zeros(d + 2);
            for i in 0..d {
                rhs[i] = -r[i];
            }
            rhs[d] = -(0..d).map(|j| self.phase[j] * z[j]).sum::<f64>();
            match arclength {
                None => {
                    full[(d + 1, d + 1)] = 1.0;
                    rhs[d + 1] = p_fixed - z[d + 1];
                }
                Some((tau, zk, ds)) => {
                    let mut g = -ds;
                    for j in 0..d + 2 {
                        full[(d + 1, j)] = tau[j] / w[j];
                        g += tau[j] * (z[j] - zk[j]) / w[j];
                    }
                    rhs[d + 1] = -g;
                }
            }
            let dz = full
                .lu()
                .solve(&rhs)
                .ok_or_else(|| stopped(z[d + 1], "singular shooting Jacobian"))?;
            let scaled_res = r
                .iter()
                .zip(w)
                .map(|(a, b)| (a / b).abs())
                .fold(0.0, f64::max);
            let scaled_dz = dz
                .iter()
                .zip(w)
                .map(|(a, b)| (a / b).abs())
                .fold(0.0, f64::max);
            history.push((scaled_res, scaled_dz));
            let damp = (self.opts.max_correction / scaled_dz).min(1.0);
            for j in 0..d + 2 {
                z[j] += damp * dz[j];
            }
            if !(z[d].is_finite() && z[d] > 0.0) {
                return Err(stopped(z[d + 1], "the period became non-positive"));
            }
            if damp >= 1.0 && (scaled_dz < tol || scaled_res < 0.1 * tol) {
                let (_, jac, locked) = self.residual_jacobian(&z, w)?;
                return Ok(Solved {
                    z,
                    jac,
                    locked,
                    iterations: it,
                });
            }
        }
        let last: Vec<String> = history
            .iter()
            .rev()
            .take(3)
            .rev()
            .map(|(r, c)| format!("{r:.1e}/{c:.1e}"))
            .collect();
        Err(stopped(
            z[d + 1],
            format!(
                "Newton did not converge in {} iterations to {tol:.0e} (scaled residual/correction \
                 of the last iterations: {})",
                self.opts.max_newton,
                last.join(", ")
            ),
        ))
    }

    /// The orbit of the solved unknowns: multipliers from M = J\[:d, :d\] + I, the amplitude from
    /// one sampled period.
    fn orbit(&self, s: &Solved) -> Result<PeriodicOrbit> {
        let d = self.d();
        // The monodromy without the memory states held fixed (each of those has the exact
        // multiplier 1 of a conserved quantity and is appended after the others).
        let free: Vec<usize> = (0..d).filter(|i| !s.locked.contains(i)).collect();
        let m = free.len();
        let mut mono = vec![0.0; m * m];
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                mono[a * m + b] = s.jac[(i, j)] + if i == j { 1.0 } else { 0.0 };
            }
        }
        let (p, period) = (s.z[d + 1], s.z[d]);
        let (mut multipliers, _, _) = eigen_dense(&mono, m, p)?;
        let d = m;
        let trivial = (0..d)
            .min_by(|&a, &b| {
                (multipliers[a] - 1.0)
                    .norm()
                    .total_cmp(&(multipliers[b] - 1.0).norm())
            })
            .unwrap_or(0);
        let floquet_max = (0..d)
            .filter(|&j| j != trivial)
            .map(|j| multipliers[j].norm())
            .fold(0.0, f64::max);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let reference = &self.reference;
        let mut sample = |y: &[f64]| {
            let r: f64 = y.iter().zip(reference).map(|(a, b)| a * b).sum();
            lo = lo.min(r);
            hi = hi.max(r);
        };
        multipliers.extend(s.locked.iter().map(|_| C64::new(1.0, 0.0)));
        let d = self.d();
        let mut x = s.z[..d].to_vec();
        let r0: f64 = x.iter().zip(reference).map(|(a, b)| a * b).sum();
        self.flow.flow(
            p,
            &mut x,
            period,
            self.opts.steps_per_period,
            &self.cancel,
            Some(&mut sample),
        )?;
        Ok(PeriodicOrbit {
            parameter: p,
            period,
            initial_state: s.z[..d].to_vec(),
            amplitude: 0.5 * (hi.max(r0) - lo.min(r0)),
            multipliers,
            trivial,
            floquet_max,
            stable: floquet_max
                < 1.0
                    - if self.flow.smooth() {
                        NEUTRAL
                    } else {
                        NEUTRAL_NONSMOOTH
                    },
            newton_iterations: s.iterations,
        })
    }

    /// Correct a guess (x₀, T) at fixed parameter `p` to a periodic orbit.
    ///
    /// # Errors
    /// [`CoreError::Stopped`] when Newton fails; the flow's errors.
    pub fn correct(&self, x0: &[f64], period: f64, p: f64) -> Result<PeriodicOrbit> {
        let (z, w) = self.start(x0, period, p)?;
        let s = self.newton(z, &w, None)?;
        self.orbit(&s)
    }

    fn start(&self, x0: &[f64], period: f64, p: f64) -> Result<(Vec<f64>, Vec<f64>)> {
        let d = self.d();
        if x0.len() != d || !(period.is_finite() && period > 0.0) || !p.is_finite() {
            return Err(CoreError::InvalidInput {
                name: "initial_state",
                value: x0.len() as f64,
                reason: "the guess needs dim states, a period > 0 [s] and a finite parameter",
            });
        }
        let mut z = x0.to_vec();
        z.push(period);
        z.push(p);
        // Sizes: positions and velocities by their own largest entry, period and parameter by
        // their values.
        let size =
            |r: std::ops::Range<usize>| x0[r].iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
        let (nq, nv) = match self.flow.layout() {
            Some((nq, nv)) if nq + nv <= d && nq > 0 && nv > 0 => (nq, nv),
            _ if d.is_multiple_of(2) && d > 0 => (d / 2, d / 2),
            _ => (0, 0),
        };
        let (sq, sv) = if nq > 0 {
            (size(0..nq), size(nq..nq + nv))
        } else {
            let s = size(0..d);
            (s, s)
        };
        // A half that is zero at the guess (a phase condition on it) takes a share of the other.
        let floor = 1e-2 * sq.max(sv);
        let (sq, sv) = (sq.max(floor), sv.max(floor));
        // Memory states (after configuration and velocities) are sized like the configuration.
        let mut w: Vec<f64> = (0..d)
            .map(|j| if j < nq || j >= nq + nv { sq } else { sv })
            .collect();
        w.push(period);
        w.push(self.opts.parameter_scale.unwrap_or(p.abs().max(1e-3)));
        Ok((z, w))
    }

    /// Unit tangent (in scaled unknowns) of the branch at a solution: the null vector of the
    /// Jacobian rows, oriented along `prev`.
    fn tangent(&self, jac: &DMatrix<f64>, w: &[f64], prev: &[f64]) -> Result<Vec<f64>> {
        let d = self.d();
        let mut full = DMatrix::zeros(d + 2, d + 2);
        for i in 0..d + 1 {
            for j in 0..d + 2 {
                full[(i, j)] = jac[(i, j)] * w[j];
            }
        }
        for j in 0..d + 2 {
            full[(d + 1, j)] = prev[j];
        }
        let mut rhs = DVector::zeros(d + 2);
        rhs[d + 1] = 1.0;
        let t = full
            .lu()
            .solve(&rhs)
            .ok_or_else(|| stopped(f64::NAN, "singular tangent system"))?;
        let norm = t.norm();
        Ok(t.iter().map(|x| x / norm).collect())
    }

    /// Trace the branch from the guess (x₀, T, p): correct at fixed p, then pseudo-arclength
    /// continuation for up to `max_points` points.
    ///
    /// # Errors
    /// The first point's failure. Later failures and cancellation end the branch with the
    /// points kept and the error in [`PeriodicBranch::error`].
    pub fn branch(&self, x0: &[f64], period: f64, p: f64) -> Result<PeriodicBranch> {
        let d = self.d();
        let (z0, w) = self.start(x0, period, p)?;
        let first = self.newton(z0, &w, None)?;
        let mut points = vec![self.orbit(&first)?];
        let mut dir = vec![0.0; d + 2];
        dir[d + 1] = self.opts.direction.signum();
        let mut tau = self.tangent(&first.jac, &w, &dir)?;
        let mut z = first.z;
        let mut ds = self.opts.step;
        let mut taus = vec![tau.clone()];
        let mut error = None;
        while points.len() < self.opts.max_points {
            let pred: Vec<f64> = (0..d + 2).map(|j| z[j] + ds * tau[j] * w[j]).collect();
            match self.newton(pred, &w, Some((&tau, &z, ds))) {
                Ok(s) => {
                    let orbit = self.orbit(&s)?;
                    let new_tau = self.tangent(&s.jac, &w, &tau)?;
                    let easy = s.iterations <= 3;
                    z = s.z;
                    tau = new_tau;
                    taus.push(tau.clone());
                    let p_now = orbit.parameter;
                    // A cycle shrunk onto the equilibrium (a Hopf point): the branch ends.
                    let vanished = orbit.amplitude < 1e-6 * points[0].amplitude;
                    points.push(orbit);
                    if vanished {
                        break;
                    }
                    if easy {
                        ds = (ds * 1.5).min(self.opts.step_max);
                    }
                    if !(self.opts.param_min..=self.opts.param_max).contains(&p_now) {
                        break;
                    }
                }
                Err(CoreError::Cancelled { .. }) => {
                    error = Some(CoreError::Cancelled {
                        completed: points.len(),
                    });
                    break;
                }
                Err(e) => {
                    if ds * 0.5 >= self.opts.step_min {
                        ds *= 0.5;
                    } else {
                        error = Some(e);
                        break;
                    }
                }
            }
        }
        let (folds, period_doublings) = locate(&points, &taus, d);
        Ok(PeriodicBranch {
            points,
            folds,
            period_doublings,
            error,
        })
    }
}

/// Folds (sign change of dp/ds) and period doublings (sign change of Π(1 + μ)) between points.
fn locate(
    points: &[PeriodicOrbit],
    taus: &[Vec<f64>],
    d: usize,
) -> (Vec<Bifurcation>, Vec<Bifurcation>) {
    let mut folds = Vec::new();
    let mut pds = Vec::new();
    let pd_test = |o: &PeriodicOrbit| {
        o.multipliers
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != o.trivial)
            .fold(C64::new(1.0, 0.0), |acc, (_, m)| acc * (m + 1.0))
            .re
    };
    let largest = points.iter().map(|o| o.amplitude).fold(0.0, f64::max);
    // The branch passing (near) the equilibrium at a Hopf point and returning on the same cycles
    // (x₀ through zero, half a period on): p is extreme there too, but the amplitude has a small
    // minimum between the two points, where at a fold it is monotonic.
    let hopf_turn = |k: usize| {
        let low = points[k - 1].amplitude.min(points[k].amplitude);
        let before = if k >= 2 {
            points[k - 2].amplitude
        } else {
            f64::INFINITY
        };
        let after = points.get(k + 1).map_or(f64::INFINITY, |o| o.amplitude);
        low < HOPF_TURN * largest && low < before && low < after
    };
    for k in 1..points.len() {
        let (a, b) = (&points[k - 1], &points[k]);
        let (ta, tb) = (taus[k - 1][d + 1], taus[k][d + 1]);
        if ta.signum() != tb.signum()
            && ta != 0.0
            && ta.abs().max(tb.abs()) >= VERTICAL
            && !hopf_turn(k)
        {
            // dp/ds linear between the points: the extremum of p at its zero.
            let f = ta / (ta - tb);
            let parameter = {
                // p(s) with p' linear from ta to tb over the step (w_p·Δs = span): the extreme
                // value at s = f·Δs.
                let span = (b.parameter - a.parameter) / (0.5 * (ta + tb));
                if span.is_finite() && (ta + tb).abs() > 1e-3 * ta.abs() {
                    a.parameter + ta * f * span * 0.5
                } else {
                    a.parameter + f * (b.parameter - a.parameter)
                }
            };
            folds.push(Bifurcation {
                parameter,
                amplitude: a.amplitude + f * (b.amplitude - a.amplitude),
                after: k - 1,
            });
        }
        let (ga, gb) = (pd_test(a), pd_test(b));
        if ga.signum() != gb.signum() && ga != 0.0 {
            let f = ga / (ga - gb);
            pds.push(Bifurcation {
                parameter: a.parameter + f * (b.parameter - a.parameter),
                amplitude: a.amplitude + f * (b.amplitude - a.amplitude),
                after: k - 1,
            });
        }
    }
    (folds, pds)
}

/// The phase and reference functionals of a model for the reference row `reference` (over the
/// DOFs): phase J·q̇ = 0 (x₀ at an extreme of the reference coordinate), amplitude J·q.
pub fn model_functionals(model: &CompiledModel, reference: &Sparse) -> (Vec<f64>, Vec<f64>) {
    let n = model.n();
    let mut phase = vec![0.0; 2 * n];
    let mut refr = vec![0.0; 2 * n];
    for &(i, c) in reference {
        phase[n + i] += c;
        refr[i] += c;
    }
    (phase, refr)
}

/// A shooting guess from a quasi-linear cycle: x₀ = \[A·Re v, −A·ω·Im v\] (the reference
/// coordinate at its maximum A, its velocity zero) and T = 2π/ω.
pub fn guess_from_quasilinear(point: &super::quasilinear::QuasiLinearPoint) -> (Vec<f64>, f64) {
    let (a, w) = (point.amplitude, point.frequency);
    let mut x0: Vec<f64> = point.mode_shape.iter().map(|v| a * v.re).collect();
    x0.extend(point.mode_shape.iter().map(|v| -a * w * v.im));
    (x0, 2.0 * std::f64::consts::PI / w)
}

/// Continue the periodic orbits of `model` in speed from the quasi-linear cycle `start`, with
/// the amplitude and phase on the reference coordinate `reference` (as
/// [`super::quasilinear::QuasiLinearOptions::reference`]).
///
/// # Errors
/// A bad reference, the first point's failure; later failures end the branch (see
/// [`Shooting::branch`]). Models with friction elements are taken (see the module docs).
pub fn model_branch(
    model: &CompiledModel,
    reference: Option<&str>,
    start: &super::quasilinear::QuasiLinearPoint,
    options: PeriodicOptions,
    cancel: Option<&CancelToken>,
) -> Result<PeriodicBranch> {
    let (x0, period) = guess_from_quasilinear(start);
    model_branch_from_state(
        model,
        reference,
        &x0,
        period,
        start.speed,
        0,
        options,
        cancel,
    )
}

/// Continue the periodic orbits of `model` in speed from a guess of one orbit: a state `x0` on
/// (or near) the cycle, \[q, q̇\] (2n values; the Jenkins slider positions are then completed by
/// [`ModelFlow::complete_guess`]) or the full shooting state \[q, q̇, z\], its period `period`
/// \[s\] and the speed `speed` \[m/s\] (e.g. a cycle settled in a simulation: the phase condition
/// moves the point to the reference coordinate's extreme). The first orbit is corrected at that
/// speed, then followed as in [`Shooting::branch`]. With `settle_periods` > 0 the completed guess
/// is first flowed that many periods (a stable cycle's slider positions and state settle onto
/// the orbit; a state taken from a simulation carries no slider positions).
///
/// # Errors
/// A bad reference or guess length, the first point's failure; later failures end the branch.
#[allow(clippy::too_many_arguments)]
pub fn model_branch_from_state(
    model: &CompiledModel,
    reference: Option<&str>,
    x0: &[f64],
    period: f64,
    speed: f64,
    settle_periods: usize,
    options: PeriodicOptions,
    cancel: Option<&CancelToken>,
) -> Result<PeriodicBranch> {
    let flow = ModelFlow::new(model)?;
    let n2 = 2 * model.n();
    if x0.len() != n2 && x0.len() != flow.dim() {
        return Err(CoreError::InvalidInput {
            name: "initial_state",
            value: x0.len() as f64,
            reason: "needs 2n values [q, q'] or the full shooting state [q, q', z]",
        });
    }
    let (_, row) = super::quasilinear::reference_row(model, reference)?;
    let (mut phase, mut refr) = model_functionals(model, &row);
    phase.resize(flow.dim(), 0.0);
    refr.resize(flow.dim(), 0.0);
    let steps = options.steps_per_period;
    let shooting = Shooting::new(&flow, phase, refr, options, cancel)?;
    let token = cancel
        .cloned()
        .unwrap_or_else(|| crate::cancel::ambient().unwrap_or_default());
    let mut x0 = if x0.len() == n2 {
        flow.complete_guess(speed, x0, period, steps, &token)?
    } else {
        x0.to_vec()
    };
    for _ in 0..settle_periods {
        flow.flow(speed, &mut x0, period, steps, &token, None)?;
    }
    shooting.branch(&x0, period, speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::quasilinear::{
        limit_cycle_branch, tests::flanged_wheelset, QuasiLinearOptions,
    };
    use std::f64::consts::PI;

    /// Hopf normal forms in Cartesian form: ṙ = r·g(r²), θ̇ = ω, with g = μ − r² (supercritical)
    /// or g = μ + r² − r⁴ (subcritical, a fold of cycles at μ = −1/4).
    struct Hopf {
        mu: f64,
        omega: f64,
        sub: bool,
    }

    impl SwitchedSystem for Hopf {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
            let r2 = y[0] * y[0] + y[1] * y[1];
            let g = if self.sub {
                self.mu + r2 - r2 * r2
            } else {
                self.mu - r2
            };
            d[0] = g * y[0] - self.omega * y[1];
            d[1] = self.omega * y[0] + g * y[1];
        }
    }

    #[test]
    fn floquet_multipliers_of_the_hopf_normal_form() {
        // r' = μr − r³: the cycle r = √μ, T = 2π/ω has multipliers 1 and exp(−2μT).
        let omega = 2.0 * PI * 1.3;
        for mu in [0.25, 1.0] {
            let flow = SystemFlow::new(
                |m: f64| {
                    Ok(Hopf {
                        mu: m,
                        omega,
                        sub: false,
                    })
                },
                mu,
            )
            .unwrap();
            let opts = PeriodicOptions {
                steps_per_period: 400,
                ..PeriodicOptions::default()
            };
            let s = Shooting::new(&flow, vec![0.0, 1.0], vec![1.0, 0.0], opts, None).unwrap();
            let o = s
                .correct(&[0.9 * mu.sqrt(), 0.0], 1.05 * 2.0 * PI / omega, mu)
                .unwrap();
            let t = 2.0 * PI / omega;
            assert!((o.period - t).abs() < 1e-9 * t, "{} vs {t}", o.period);
            assert!((o.amplitude - mu.sqrt()).abs() < 1e-8, "{}", o.amplitude);
            let nontrivial = o.multipliers[1 - o.trivial];
            let expect = (-2.0 * mu * t).exp();
            assert!((o.multipliers[o.trivial] - 1.0).norm() < 1e-6);
            assert!(
                (nontrivial - expect).norm() < 1e-6,
                "{nontrivial} vs {expect}"
            );
            assert!(o.stable && (o.floquet_max - expect).abs() < 1e-6);
        }
    }

    #[test]
    fn continuation_through_the_fold_of_the_subcritical_hopf_form() {
        // r' = r(μ + r² − r⁴): cycles r² = (1 ± √(1 + 4μ))/2, a fold at μ = −1/4, r² = 1/2; the
        // outer cycles are stable (multiplier exp(T·(2r² − 4r⁴)) < 1), the inner unstable.
        let omega = 2.0 * PI;
        let flow = SystemFlow::new(
            |m: f64| {
                Ok(Hopf {
                    mu: m,
                    omega,
                    sub: true,
                })
            },
            0.0,
        )
        .unwrap();
        let opts = PeriodicOptions {
            steps_per_period: 400,
            step: 0.05,
            step_max: 0.1,
            max_points: 60,
            param_min: -0.3,
            param_max: -0.03,
            direction: -1.0,
            parameter_scale: Some(0.1),
            ..PeriodicOptions::default()
        };
        let s = Shooting::new(&flow, vec![0.0, 1.0], vec![1.0, 0.0], opts, None).unwrap();
        // Start on the outer branch at μ = −0.05 (r² = (1 + √0.8)/2); stop before the inner branch
        // reaches the Hopf point μ = 0, where it shrinks onto the equilibrium.
        let r0 = (0.5 * (1.0 + 0.8f64.sqrt())).sqrt();
        let b = s.branch(&[r0, 0.0], 1.0, -0.05).unwrap();
        assert!(b.error.is_none(), "{:?}", b.error);
        assert_eq!(b.folds.len(), 1, "{:?}", b.folds);
        let fold = b.folds[0];
        assert!(
            (fold.parameter + 0.25).abs() < 2e-4,
            "fold at {}",
            fold.parameter
        );
        assert!(
            (fold.amplitude - 0.5f64.sqrt()).abs() < 0.02,
            "{}",
            fold.amplitude
        );
        let t = 1.0;
        for o in &b.points {
            let r2 = o.amplitude * o.amplitude;
            let g = o.parameter + r2 - r2 * r2;
            assert!(
                g.abs() < 1e-7,
                "off the cycle: μ = {}, r = {}",
                o.parameter,
                o.amplitude
            );
            let expect = (t * (2.0 * r2 - 4.0 * r2 * r2)).exp();
            let m = o.multipliers[1 - o.trivial].re;
            assert!((m - expect).abs() < 1e-6, "{m} vs {expect}");
            assert_eq!(o.stable, r2 > 0.5, "r² = {r2}");
        }
        assert!(b.points.iter().any(|o| !o.stable) && b.points.iter().any(|o| o.stable));
    }

    /// The belt-driven oscillator: m·ẍ + k·x = F on a belt moving at v₀, with static friction
    /// F_s and kinetic F_k < F_s. Stuck, the mass rides the belt (ẋ = v₀) until k·x reaches F_s;
    /// slipping, F = F_k·sgn(v₀ − ẋ), until the relative velocity returns to zero.
    struct Belt {
        omega: f64,
        x_static: f64,
        x_kinetic: f64,
        v0: f64,
        /// 0 stuck, ±1 slipping with sgn(v₀ − ẋ).
        mode: f64,
        started: bool,
    }

    impl Belt {
        fn new(v0: f64) -> Self {
            Belt {
                omega: 2.0 * PI,
                x_static: 0.02,
                x_kinetic: 0.01,
                v0,
                mode: 0.0,
                started: false,
            }
        }
        /// Closed form of the stick-slip cycle: (period [s], amplitude of x [m]).
        fn cycle(&self) -> (f64, f64) {
            let delta = self.x_static - self.x_kinetic;
            let beta = (self.v0 / (self.omega * delta)).atan();
            let r = delta.hypot(self.v0 / self.omega);
            ((PI + 2.0 * beta) / self.omega + 2.0 * delta / self.v0, r)
        }
    }

    impl SwitchedSystem for Belt {
        fn dim(&self) -> usize {
            2
        }
        fn event_count(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = y[1];
            let w2 = self.omega * self.omega;
            d[1] = if self.mode == 0.0 {
                0.0
            } else {
                w2 * (self.mode * self.x_kinetic - y[0])
            };
        }
        fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
            g[0] = if self.mode == 0.0 {
                self.x_static - y[0].abs()
            } else {
                self.mode * (self.v0 - y[1])
            };
        }
        fn on_event(&mut self, _i: usize, _t: f64, y: &mut [f64]) {
            if self.mode == 0.0 {
                // Break-away: the spring pulls the mass back against the belt.
                self.mode = if y[0] > 0.0 { 1.0 } else { -1.0 };
            } else {
                self.mode = 0.0;
                y[1] = self.v0;
            }
        }
        fn end_step(&mut self, _t: f64, y: &mut [f64], inspect: bool) {
            if !self.started {
                // The discrete state from the starting state.
                self.started = true;
                let rel = self.v0 - y[1];
                self.mode = if rel.abs() > 1e-9 { rel.signum() } else { 0.0 };
                if self.mode == 0.0 {
                    y[1] = self.v0;
                }
            }
            if inspect {
                let mut g = [0.0];
                self.events(0.0, y, &mut g);
                if g[0] < 0.0 {
                    self.on_event(0, 0.0, y);
                }
            }
        }
    }

    #[test]
    fn stick_slip_cycle_of_the_belt_oscillator_against_its_closed_form() {
        // Every orbit leaves the stick phase at the same state (x_s, v₀), so the monodromy has
        // rank one: multipliers 1 (the flow direction) and exactly 0.
        let flow = SystemFlow::new(|v0: f64| Ok(Belt::new(v0)), 0.05).unwrap();
        assert!(!flow.smooth());
        let opts = PeriodicOptions {
            steps_per_period: 1000,
            step: 0.05,
            step_max: 0.1,
            max_points: 12,
            param_min: 0.02,
            param_max: 0.2,
            direction: 1.0,
            ..PeriodicOptions::default()
        };
        let s = Shooting::new(&flow, vec![0.0, 1.0], vec![1.0, 0.0], opts, None).unwrap();
        let (t0, r0) = Belt::new(0.05).cycle();
        let b = s.branch(&[0.01 + 0.9 * r0, 0.0], 1.05 * t0, 0.05).unwrap();
        assert!(b.error.is_none(), "{:?}", b.error);
        assert!(b.points.len() >= 10 && b.folds.is_empty() && b.period_doublings.is_empty());
        for o in &b.points {
            let (t, r) = Belt::new(o.parameter).cycle();
            assert!((o.period - t).abs() < 1e-6 * t, "T {} vs {t}", o.period);
            // The amplitude is sampled at the steps (and events) of the orbit: the peak falls
            // between two steps, so it is low by up to (ω·h)²/8 of it.
            let h = o.period / 1000.0;
            let sampling = 0.125 * (2.0 * PI * h).powi(2);
            assert!(
                (o.amplitude - r).abs() < 1e-6 * r + sampling * r,
                "A {} vs {r}",
                o.amplitude
            );
            // The orbit's extreme itself (the shooting point x₀ at ẋ = 0) is exact.
            assert!((o.initial_state[0] - (0.01 + r)).abs() < 1e-6 * r);
            assert!((o.multipliers[o.trivial] - 1.0).norm() < 1e-6);
            assert!(o.floquet_max < 1e-6, "{:?}", o.multipliers);
            assert!(o.stable);
        }
    }

    #[test]
    fn friction_models_get_memory_states() {
        let m = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let flow = ModelFlow::new(&m).unwrap();
        assert!(flow.memory_count() > 0 && !flow.smooth());
        assert_eq!(flow.dim(), 2 * m.n() + flow.memory_count());
    }

    /// The 5 DOF study of docs/validation/limit_cycles.md and the Rust cost figures of
    /// benches/RESULTS.md (slow: about 2 minutes; env A0, N, DIR, MAXP, STEP, STEPMAX vary it).
    #[test]
    #[ignore = "a study of about 2 minutes, not a unit test: its default-run check is tests/test_limit_cycles.py; run it with --ignored explore_5dof"]
    fn explore_5dof() {
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let q = QuasiLinearOptions {
            amplitude_min: 5e-4,
            amplitude_max: 0.012,
            amplitude_step: 2.5e-4,
            speed_max: 80.0,
            ..QuasiLinearOptions::default()
        };
        let ql = limit_cycle_branch(&model, &q, None).unwrap();
        for p in &ql.points {
            println!(
                "ql A {:.5} V {:.4} stable {}",
                p.amplitude, p.speed, p.stable
            );
        }
        let amp: f64 = std::env::var("A0")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.008);
        let steps: usize = std::env::var("N")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(1000);
        let start = ql
            .points
            .iter()
            .find(|p| p.amplitude >= amp)
            .unwrap()
            .clone();
        let env = |k: &str, d: f64| -> f64 {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(d)
        };
        let opts = PeriodicOptions {
            steps_per_period: steps,
            max_points: env("MAXP", 40.0) as usize,
            step: env("STEP", 0.05),
            step_max: env("STEPMAX", 0.2),
            param_min: 5.0,
            param_max: 80.0,
            direction: env("DIR", -1.0),
            ..PeriodicOptions::default()
        };
        let t = std::time::Instant::now();
        let b = model_branch(&model, None, &start, opts, None);
        println!("elapsed {:?}", t.elapsed());
        match b {
            Ok(b) => {
                for o in &b.points {
                    let mut m: Vec<f64> = o.multipliers.iter().map(|z| z.norm()).collect();
                    m.sort_by(|a, b| b.total_cmp(a));
                    println!(
                        "orbit V {:.4} A {:.5} T {:.4} fmax {:.4} stable {} it {} |mu| {:.3?}",
                        o.parameter,
                        o.amplitude,
                        o.period,
                        o.floquet_max,
                        o.stable,
                        o.newton_iterations,
                        m
                    );
                }
                println!("folds {:?} err {:?}", b.folds, b.error);
                // The acceptance's 10 % in amplitude against the quasi-linear curve on its falling
                // part (5.6–11.7 mm), at each orbit's speed.
                let falling: Vec<_> = ql.points.iter().filter(|p| p.amplitude > 5.6e-3).collect();
                let mut compared = 0;
                for o in b
                    .points
                    .iter()
                    .filter(|o| (5.6e-3..11.7e-3).contains(&o.amplitude))
                {
                    let q = falling
                        .windows(2)
                        .find(|w| (w[0].speed - o.parameter) * (w[1].speed - o.parameter) <= 0.0)
                        .map(|w| {
                            w[0].amplitude
                                + (o.parameter - w[0].speed) / (w[1].speed - w[0].speed)
                                    * (w[1].amplitude - w[0].amplitude)
                        });
                    if let Some(q) = q {
                        assert!((q - o.amplitude).abs() < 0.10 * o.amplitude, "{q} vs {o:?}");
                        compared += 1;
                    }
                }
                assert!(compared >= 5, "{compared} orbits compared");
            }
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn a_branch_from_a_given_state_finds_the_same_orbit() {
        // The flanged wheelset's orbit from the quasi-linear start, then from its own state
        // perturbed by 1 % (and its period by 1 %): the same orbit to the Newton tolerance.
        let model = flanged_wheelset().compile().unwrap();
        let q = QuasiLinearOptions {
            amplitude_min: 0.014,
            amplitude_max: 0.015,
            amplitude_step: 5e-4,
            speed_max: 400.0,
            ..QuasiLinearOptions::default()
        };
        let ql = limit_cycle_branch(&model, &q, None).unwrap();
        let opts = PeriodicOptions {
            max_points: 1,
            ..PeriodicOptions::default()
        };
        let start = ql.points.last().unwrap();
        let a = model_branch(&model, None, start, opts.clone(), None).unwrap();
        let o = &a.points[0];
        let x: Vec<f64> = o.initial_state.iter().map(|v| 1.01 * v).collect();
        let b = model_branch_from_state(
            &model,
            None,
            &x,
            1.01 * o.period,
            o.parameter,
            0,
            opts.clone(),
            None,
        )
        .unwrap();
        let p = &b.points[0];
        assert!((p.period - o.period).abs() < 1e-9 * o.period);
        assert!((p.amplitude - o.amplitude).abs() < 1e-9 * o.amplitude);
        assert!((p.floquet_max - o.floquet_max).abs() < 1e-6);
        // Settling a stable orbit's own state keeps it.
        let c = model_branch_from_state(
            &model,
            None,
            &o.initial_state,
            o.period,
            o.parameter,
            2,
            opts.clone(),
            None,
        )
        .unwrap();
        assert!((c.points[0].amplitude - o.amplitude).abs() < 1e-9 * o.amplitude);
        let bad =
            model_branch_from_state(&model, None, &x[..3], o.period, o.parameter, 0, opts, None);
        assert!(matches!(
            bad,
            Err(CoreError::InvalidInput {
                name: "initial_state",
                ..
            })
        ));
    }

    /// Study (docs/validation/limit_cycles.md, "5 DOF half car"): the shooting Newton on the 5 DOF
    /// car's flange-bounded cycle, from a state settled in a simulation read from the file in env
    /// X0 ("speed period q... q'...", e.g. from `freightdyn.analysis.limit_cycles.simulated_cycle`).
    /// Prints the residual over the settling periods, the finite-difference monodromy's
    /// multipliers at the guess and Newton's residual/correction history; env N (steps per
    /// period), MAXN, FD (difference step), MAXC (largest correction), SETTLE vary it.
    #[test]
    #[ignore = "a study, not a unit test: run it with --ignored explore_5dof_stable"]
    fn explore_5dof_stable() {
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let env = |k: &str, d: f64| -> f64 {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(d)
        };
        let text = std::fs::read_to_string(std::env::var("X0").unwrap()).unwrap();
        let vals: Vec<f64> = text
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        let (speed, period, x0) = (vals[0], vals[1], &vals[2..]);
        let flow = ModelFlow::new(&model).unwrap();
        let steps = env("N", 2000.0) as usize;
        let token = CancelToken::default();
        let mut x = flow
            .complete_guess(speed, x0, period, steps, &token)
            .unwrap();
        for _ in 0..env("SETTLE", 3.0) as usize {
            let before = x.clone();
            flow.flow(speed, &mut x, period, steps, &token, None)
                .unwrap();
            let r: Vec<f64> = x.iter().zip(&before).map(|(a, b)| a - b).collect();
            println!(
                "settle residual max {:.3e}",
                r.iter().fold(0.0f64, |m, v| m.max(v.abs()))
            );
        }
        let (_, row) = super::super::quasilinear::reference_row(&model, None).unwrap();
        let (mut phase, mut refr) = model_functionals(&model, &row);
        phase.resize(flow.dim(), 0.0);
        refr.resize(flow.dim(), 0.0);
        {
            let opts = PeriodicOptions {
                steps_per_period: steps,
                fd_step: env("FD", 1e-6),
                ..PeriodicOptions::default()
            };
            let shooting = Shooting::new(&flow, phase.clone(), refr.clone(), opts, None).unwrap();
            let (z, w) = shooting.start(&x, period, speed).unwrap();
            let (r, jac, locked) = shooting.residual_jacobian(&z, &w).unwrap();
            let d = flow.dim();
            let m = free_multipliers(&jac, &locked, d, speed);
            println!("locked {locked:?} w {w:.3?}");
            println!("r {:.3?}", r);
            println!("|mu|,arg {m:.4?}");
            println!(
                "ell.f {}",
                (0..d).map(|j| phase[j] * jac[(j, d)]).sum::<f64>()
            );
            // The period column by differences in T against f(φ_T) of the [q, q̇] part.
            let end = shooting.flow_end(&z[..d], z[d], speed).unwrap();
            let mut f = vec![0.0; d];
            flow.rhs(speed, &end, &mut f).unwrap();
            let n2 = 2 * model.n();
            let col = |c: usize| (0..n2).map(|i| jac[(i, c)]).collect::<Vec<f64>>();
            println!("dphi/dT by differences {:.4?}", col(d));
            println!("f(phi_T)               {:.4?}", &f[..n2]);
            println!("dphi/dp {:.4?}", col(d + 1));
        }
        for maxn in 1..=env("MAXN", 4.0) as usize {
            let opts = PeriodicOptions {
                steps_per_period: steps,
                max_newton: maxn,
                fd_step: env("FD", 1e-6),
                max_correction: env("MAXC", 0.25),
                ..PeriodicOptions::default()
            };
            let shooting = Shooting::new(&flow, phase.clone(), refr.clone(), opts, None).unwrap();
            match shooting.correct(&x, period, speed) {
                Ok(o) => {
                    println!(
                        "converged in {} T {} A {} fmax {} mu {:.4?}",
                        o.newton_iterations, o.period, o.amplitude, o.floquet_max, o.multipliers
                    );
                    break;
                }
                Err(e) => println!("max_newton {maxn}: {e}"),
            }
        }
    }

    #[test]
    fn flanged_wheelset_exact_cycles_against_harmonic_balance() {
        let model = flanged_wheelset().compile().unwrap();
        let q = QuasiLinearOptions {
            amplitude_min: 2e-3,
            amplitude_max: 0.03,
            amplitude_step: 1e-3,
            speed_max: 400.0,
            ..QuasiLinearOptions::default()
        };
        let ql = limit_cycle_branch(&model, &q, None).unwrap();
        let start = ql
            .points
            .iter()
            .find(|p| p.amplitude > 0.015)
            .unwrap()
            .clone();
        let opts = PeriodicOptions {
            steps_per_period: 800,
            max_points: 25,
            step: 0.05,
            step_max: 0.1,
            param_min: 80.0,
            direction: -1.0,
            ..PeriodicOptions::default()
        };
        let b = model_branch(&model, None, &start, opts, None).unwrap();
        assert!(b.error.is_none(), "{:?}", b.error);
        let mut compared = 0;
        for o in b.points.iter().filter(|o| o.stable && o.amplitude > 9.5e-3) {
            // Quasi-linear amplitude at this speed, interpolated on the branch.
            let ql_amp = ql
                .points
                .windows(2)
                .find(|w| (w[0].speed - o.parameter) * (w[1].speed - o.parameter) <= 0.0)
                .map(|w| {
                    w[0].amplitude
                        + (o.parameter - w[0].speed) / (w[1].speed - w[0].speed)
                            * (w[1].amplitude - w[0].amplitude)
                });
            if let Some(q) = ql_amp {
                // The issue's acceptance: within 10 % in amplitude. Measured up to 5.4 % just above
                // the flange clearance (A = 9.8 mm at 90.4 m/s, where the branch turns steeply),
                // 0.3 to 1.8 % above it (docs/validation/limit_cycles.md).
                assert!(
                    (q - o.amplitude).abs() < 0.10 * o.amplitude,
                    "V {}: {q} vs {}",
                    o.parameter,
                    o.amplitude
                );
                compared += 1;
            }
        }
        assert!(compared >= 10, "{compared} orbits compared");
    }

    /// Study (docs/validation/limit_cycles.md, "5 DOF half car: the stable flange-bounded
    /// branch", step study): the 5 DOF car from a 12.5 mm lateral disturbance of the leading
    /// wheelset at speed V (env, default 25 m/s) for TEND s (default 40) with the shooting's
    /// integrator (RK4, Jenkins sliders committed at step ends) at each step of HS (comma list,
    /// default 1e-4,2.5e-5,1e-5 s), twice: from the disturbance and from it + 1e-9 m. Prints the
    /// last cycles' maxima (the Poincaré section at the reference velocity's zero), the ten-cycle
    /// amplitude spread, the two runs' separation, and with MONO=1 the finite-difference
    /// monodromy's largest multipliers at the settled state with N = T/h steps per period.
    #[test]
    #[ignore = "a study, not a unit test: run it with --ignored study_5dof_flange_resolution"]
    fn study_5dof_flange_resolution() {
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let env = |k: &str, d: f64| -> f64 {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(d)
        };
        let hs: Vec<f64> = std::env::var("HS")
            .unwrap_or_else(|_| "1e-4,2.5e-5,1e-5".into())
            .split(',')
            .map(|v| v.trim().parse().unwrap())
            .collect();
        let (v, tend) = (env("V", 25.0), env("TEND", 40.0));
        let flow = ModelFlow::new(&model).unwrap();
        let d = flow.dim();
        let (_, row) = super::super::quasilinear::reference_row(&model, None).unwrap();
        let (phase, refr) = model_functionals(&model, &row);
        let token = CancelToken::default();
        for &h in &hs {
            let steps = (tend / h).round() as usize;
            let mut runs = Vec::new();
            let mut ends = Vec::new();
            for pert in [0.0, 1e-9] {
                let mut x = vec![0.0; d];
                // The leading wheelset's lateral: its DOF of the largest coefficient.
                let &(i, c) = row
                    .iter()
                    .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                    .unwrap();
                x[i] = (env("A0", 0.0125) + pert) / c;
                let mut rec: Vec<(f64, f64)> = Vec::with_capacity(steps);
                let t0 = std::time::Instant::now();
                flow.flow(
                    v,
                    &mut x,
                    tend,
                    steps,
                    &token,
                    Some(&mut |y: &[f64]| {
                        let r: f64 = y.iter().zip(&refr).map(|(a, b)| a * b).sum();
                        let u: f64 = y.iter().zip(&phase).map(|(a, b)| a * b).sum();
                        rec.push((r, u));
                    }),
                )
                .unwrap();
                println!("h {h:e} pert {pert:e}: {steps} steps in {:?}", t0.elapsed());
                runs.push(rec);
                ends.push(x);
            }
            // Maxima and minima of the reference (its velocity through zero), by a parabola
            // through the three samples around each discrete extreme.
            let extremes = |rec: &[(f64, f64)]| {
                let mut maxima = Vec::new();
                let mut minima = Vec::new();
                for k in 1..rec.len() - 1 {
                    let (a, b, c) = (rec[k - 1].0, rec[k].0, rec[k + 1].0);
                    let den = a - 2.0 * b + c;
                    if den == 0.0 {
                        continue;
                    }
                    let s = 0.5 * (a - c) / den;
                    let val = b - 0.25 * (a - c) * s;
                    let t = (k as f64 + 1.0 + s) * h;
                    if b > a && b >= c {
                        maxima.push((t, val));
                    } else if b < a && b <= c {
                        minima.push((t, val));
                    }
                }
                (maxima, minima)
            };
            let (mx, mn) = extremes(&runs[0]);
            let nc = mx.len().min(mn.len());
            let amps: Vec<f64> = (0..nc).map(|k| 0.5 * (mx[k].1 - mn[k].1)).collect();
            let last = &amps[nc.saturating_sub(10)..];
            let (lo, hi) = last
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), a| {
                    (l.min(*a), u.max(*a))
                });
            let per = (mx[mx.len() - 1].0 - mx[mx.len() - 11].0) / 10.0;
            println!(
                "h {h:e}: {nc} cycles, last-10 amplitude {:.7} mm spread {:.3e} m ({:.2e} rel), period {per:.6} s",
                1e3 * last.iter().sum::<f64>() / last.len() as f64,
                hi - lo,
                (hi - lo) / hi
            );
            let tail: Vec<String> = mx[mx.len().saturating_sub(30)..]
                .iter()
                .map(|(_, m)| format!("{:.9}", 1e3 * m))
                .collect();
            println!("h {h:e}: last maxima [mm] {}", tail.join(" "));
            // Early and late spreads (quarters of the run).
            for q in 1..=4 {
                let k1 = nc * q / 4;
                let k0 = k1.saturating_sub(10);
                let w = &amps[k0..k1];
                let (l, u) = w
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), a| {
                        (l.min(*a), u.max(*a))
                    });
                println!("h {h:e}: quarter {q} ten-cycle spread {:.3e} m", u - l);
            }
            let sep = |t0: f64, t1: f64| {
                let (k0, k1) = ((t0 / h) as usize, ((t1 / h) as usize).min(steps));
                (k0..k1)
                    .map(|k| (runs[0][k].0 - runs[1][k].0).abs())
                    .fold(0.0, f64::max)
            };
            println!(
                "h {h:e}: separation of the 1e-9 m twin: [0,1] s {:.3e}, [1,5] s {:.3e}, [5,10] s {:.3e}, last 10 s {:.3e} m",
                sep(0.0, 1.0),
                sep(1.0, 5.0),
                sep(5.0, 10.0),
                sep(tend - 10.0, tend)
            );
            if env("MONO", 0.0) > 0.0 {
                let n = (per / h).round() as usize;
                let opts = PeriodicOptions {
                    steps_per_period: n,
                    fd_step: env("FD", 1e-6),
                    ..PeriodicOptions::default()
                };
                let mut ph = phase.clone();
                ph.resize(d, 0.0);
                let mut rf = refr.clone();
                rf.resize(d, 0.0);
                let shooting = Shooting::new(&flow, ph, rf, opts, None).unwrap();
                let (z, w) = shooting.start(&ends[0], per, v).unwrap();
                let (r, jac, locked) = shooting.residual_jacobian(&z, &w).unwrap();
                let m = free_multipliers(&jac, &locked, d, v);
                let rs = r
                    .iter()
                    .zip(&w)
                    .map(|(a, b)| (a / b).abs())
                    .fold(0.0, f64::max);
                println!("h {h:e}: N {n}, scaled residual {rs:.3e}, locked {locked:?}");
                println!("h {h:e}: |mu|,arg {:.4?}", &m[..6.min(m.len())]);
            }
            if env("SHOOT", 0.0) > 0.0 {
                let n = (per / h).round() as usize;
                let mut ph = phase.clone();
                ph.resize(d, 0.0);
                let mut rf = refr.clone();
                rf.resize(d, 0.0);
                for maxn in [1, 2, 4, env("MAXN", 8.0) as usize] {
                    let opts = PeriodicOptions {
                        steps_per_period: n,
                        max_newton: maxn,
                        fd_step: env("FD", 1e-6),
                        tolerance: env("TOL", 1e-10),
                        ..PeriodicOptions::default()
                    };
                    let shooting =
                        Shooting::new(&flow, ph.clone(), rf.clone(), opts, None).unwrap();
                    let t0 = std::time::Instant::now();
                    match shooting.correct(&ends[0], per, v) {
                        Ok(o) => {
                            let mut m: Vec<(f64, f64)> =
                                o.multipliers.iter().map(|z| (z.norm(), z.arg())).collect();
                            m.sort_by(|a, b| b.0.total_cmp(&a.0));
                            println!(
                                "h {h:e}: shooting N {n} converged in {} its ({:?}): T {:.7} A {:.7} mm fmax {:.4} |mu|,arg {:.4?}",
                                o.newton_iterations,
                                t0.elapsed(),
                                o.period,
                                1e3 * o.amplitude,
                                o.floquet_max,
                                &m[..6.min(m.len())]
                            );
                            break;
                        }
                        Err(e) => println!("h {h:e}: shooting N {n} max_newton {maxn}: {e}"),
                    }
                }
            }
        }
    }

    /// The FD monodromy's multipliers (modulus, argument; largest first) from the shooting
    /// Jacobian's first d columns, without the memory states held fixed (whose rows are e_i).
    /// Scale of state component `j` in the growth norm: positions and slider memory by 1,
    /// velocities (components n..2n) by 1/ω \[s\].
    fn period_scale(j: usize, n: usize, omega: f64) -> f64 {
        if (n..2 * n).contains(&j) {
            1.0 / omega
        } else {
            1.0
        }
    }

    /// Growth per period of a perturbation of size `delta` about the flow from `x` over `periods`
    /// periods of `steps` steps (period `per` \[s\], speed `v` \[m/s\]), in the scaled norm of
    /// [`period_scale`], started along a fixed pseudo-random direction (deterministic) and
    /// renormalised every period; also the last direction.
    #[allow(clippy::too_many_arguments)]
    fn period_growth(
        flow: &ModelFlow,
        v: f64,
        x: &[f64],
        per: f64,
        steps: usize,
        n: usize,
        delta: f64,
        periods: usize,
    ) -> (Vec<f64>, Vec<f64>) {
        let d = x.len();
        let omega = 2.0 * PI / per;
        let norm = |u: &[f64]| {
            u.iter()
                .enumerate()
                .map(|(j, a)| (a * period_scale(j, n, omega)).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let token = CancelToken::default();
        let mut u: Vec<f64> = (0..d)
            .map(|j| ((j as f64 + 1.0) * 12.9898).sin() / period_scale(j, n, omega))
            .collect();
        let nu = norm(&u);
        u.iter_mut().for_each(|a| *a /= nu);
        let mut base = x.to_vec();
        let mut growth = Vec::with_capacity(periods);
        for _ in 0..periods {
            let mut pert: Vec<f64> = base.iter().zip(&u).map(|(a, b)| a + delta * b).collect();
            flow.flow(v, &mut base, per, steps, &token, None).unwrap();
            flow.flow(v, &mut pert, per, steps, &token, None).unwrap();
            let diff: Vec<f64> = pert.iter().zip(&base).map(|(a, b)| a - b).collect();
            let g = norm(&diff) / delta;
            growth.push(g);
            u = diff.iter().map(|a| a / (g * delta)).collect();
        }
        (growth, u)
    }

    fn free_multipliers(jac: &DMatrix<f64>, locked: &[usize], d: usize, v: f64) -> Vec<(f64, f64)> {
        let free: Vec<usize> = (0..d).filter(|i| !locked.contains(i)).collect();
        let m = free.len();
        let mut mono = vec![0.0; m * m];
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                mono[a * m + b] = jac[(i, j)] + if i == j { 1.0 } else { 0.0 };
            }
        }
        let (mu, _, _) = eigen_dense(&mono, m, v).unwrap();
        let mut out: Vec<(f64, f64)> = mu.iter().map(|z| (z.norm(), z.arg())).collect();
        out.sort_by(|a, b| b.0.total_cmp(&a.0));
        out
    }

    /// Study (docs/validation/limit_cycles.md, "5 DOF half car: the stable flange-bounded
    /// branch"): the sensitivity of the settled flange-bounded motion. Settles TSET s (default
    /// 20) from the 12.5 mm disturbance at speed V with the shooting's integrator at N steps per
    /// period PER \[s\] (env; default the 25 m/s period 0.884234 s), then: the growth per period
    /// of a perturbation of DELTA (renormalised each period, K periods: the largest Lyapunov
    /// multiplier of the period map), the FD monodromy for each difference step of FDS.
    #[test]
    #[ignore = "a study, not a unit test: run it with --ignored study_5dof_flange_sensitivity"]
    fn study_5dof_flange_sensitivity() {
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let env = |k: &str, d: f64| -> f64 {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(d)
        };
        let list = |k: &str, d: &str| -> Vec<f64> {
            std::env::var(k)
                .unwrap_or_else(|_| d.into())
                .split(',')
                .map(|v| v.trim().parse().unwrap())
                .collect()
        };
        let (v, per, tset) = (env("V", 25.0), env("PER", 0.884234), env("TSET", 20.0));
        let flow = ModelFlow::new(&model).unwrap();
        let d = flow.dim();
        let n = model.n();
        let (_, row) = super::super::quasilinear::reference_row(&model, None).unwrap();
        let (mut phase, mut refr) = model_functionals(&model, &row);
        phase.resize(d, 0.0);
        refr.resize(d, 0.0);
        let token = CancelToken::default();
        for nper in list("NS", "2000,8000,20000") {
            let steps = nper as usize;
            let h = per / nper;
            let mut x = vec![0.0; d];
            let &(i, c) = row
                .iter()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .unwrap();
            x[i] = 0.0125 / c;
            let ns = (tset / per).round() as usize;
            flow.flow(v, &mut x, ns as f64 * per, ns * steps, &token, None)
                .unwrap();
            let mut y = x.clone();
            flow.flow(v, &mut y, per, steps, &token, None).unwrap();
            let res = x
                .iter()
                .zip(&y)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!("N {steps} (h {h:.3e}): settled {ns} periods, one-period residual {res:.3e}");
            let omega = 2.0 * PI / per;
            let scale = |j: usize| period_scale(j, n, omega);
            for delta in list("DELTA", "1e-10,1e-8") {
                let periods = env("K", 20.0) as usize;
                let (growth, u) = period_growth(&flow, v, &x, per, steps, n, delta, periods);
                let mut comp: Vec<(f64, String)> = u
                    .iter()
                    .enumerate()
                    .map(|(j, a)| {
                        let name = if j < n {
                            model.dof_names[j].clone()
                        } else if j < 2 * n {
                            format!("{}'", model.dof_names[j - n])
                        } else {
                            format!("z{}", j - 2 * n)
                        };
                        ((a * scale(j)).abs(), name)
                    })
                    .collect();
                comp.sort_by(|a, b| b.0.total_cmp(&a.0));
                println!(
                    "N {steps}: delta {delta:e}: growing direction {:.3?}",
                    &comp[..6.min(d)]
                );
                let geo = growth.iter().map(|g| g.ln()).sum::<f64>() / growth.len() as f64;
                println!(
                    "N {steps}: delta {delta:e}: growth per period {:.3?}, geometric mean {:.4}",
                    growth,
                    geo.exp()
                );
            }
            if let Ok(path) = std::env::var("RET") {
                // The Poincaré section at the reference's maxima over NR periods: the successive
                // maxima (parabola through the samples around each), one per line.
                let nr = env("NR", 200.0) as usize;
                let mut y = x.clone();
                let mut rec: Vec<f64> = Vec::with_capacity(nr * steps);
                let mut states: Vec<Vec<f64>> = Vec::with_capacity(nr * steps);
                flow.flow(
                    v,
                    &mut y,
                    nr as f64 * per,
                    nr * steps,
                    &token,
                    Some(&mut |s: &[f64]| {
                        rec.push(s.iter().zip(&refr).map(|(a, b)| a * b).sum());
                        states.push(s.to_vec());
                    }),
                )
                .unwrap();
                // Each line: time, the maximum, then [q, q̇] at the sample nearest it.
                let mut out = String::new();
                for k in 1..rec.len() - 1 {
                    let (a, b, c) = (rec[k - 1], rec[k], rec[k + 1]);
                    if b > a && b >= c {
                        let den = a - 2.0 * b + c;
                        let s = 0.5 * (a - c) / den;
                        out.push_str(&format!(
                            "{:.15e} {:.15e}",
                            (k as f64 + 1.0 + s) * h,
                            b - 0.25 * (a - c) * s
                        ));
                        for q in &states[k] {
                            out.push_str(&format!(" {q:.15e}"));
                        }
                        out.push('\n');
                    }
                }
                std::fs::write(format!("{path}_{steps}.txt"), out).unwrap();
            }
            for fd in list("FDS", "1e-8,1e-6,1e-4") {
                let opts = PeriodicOptions {
                    steps_per_period: steps,
                    fd_step: fd,
                    ..PeriodicOptions::default()
                };
                let shooting =
                    Shooting::new(&flow, phase.clone(), refr.clone(), opts, None).unwrap();
                let (z, w) = shooting.start(&x, per, v).unwrap();
                let (_, jac, locked) = shooting.residual_jacobian(&z, &w).unwrap();
                let m = free_multipliers(&jac, &locked, d, v);
                println!(
                    "N {steps}: fd {fd:e}: locked {locked:?} |mu|,arg {:.4?}",
                    &m[..5.min(m.len())]
                );
            }
            if env("SHOOT", 1.0) > 0.0 {
                // Start on the phase section: the step after which the reference velocity turns
                // from positive to negative (a maximum), found over one period.
                let mut vel = Vec::with_capacity(steps);
                let mut probe = x.clone();
                flow.flow(
                    v,
                    &mut probe,
                    per,
                    steps,
                    &token,
                    Some(&mut |y: &[f64]| {
                        vel.push(y.iter().zip(&phase).map(|(a, b)| a * b).sum::<f64>())
                    }),
                )
                .unwrap();
                let k = (1..vel.len())
                    .find(|&k| vel[k - 1] > 0.0 && vel[k] <= 0.0)
                    .unwrap()
                    + 1;
                let mut xs = x.clone();
                flow.flow(v, &mut xs, k as f64 * h, k, &token, None)
                    .unwrap();
                let opts = PeriodicOptions {
                    steps_per_period: steps,
                    max_newton: env("MAXN", 8.0) as usize,
                    fd_step: env("FD", 1e-6),
                    tolerance: env("TOL", 1e-10),
                    ..PeriodicOptions::default()
                };
                let shooting =
                    Shooting::new(&flow, phase.clone(), refr.clone(), opts, None).unwrap();
                match shooting.correct(&xs, per, v) {
                    Ok(o) => println!(
                        "N {steps}: shooting converged in {}: T {:.7} A {:.7} mm fmax {:.4}",
                        o.newton_iterations,
                        o.period,
                        1e3 * o.amplitude,
                        o.floquet_max
                    ),
                    Err(e) => println!("N {steps}: shooting: {e}"),
                }
            }
        }
    }

    /// The finding of docs/validation/limit_cycles.md ("5 DOF half car: the stable
    /// flange-bounded branch"): the motion the 5 DOF car settles on at 25 m/s in flange contact
    /// expands a small perturbation about tenfold per period (the renormalised growth of a
    /// 1e-10 perturbation along the settled trajectory, the flow itself, not a derivative), and
    /// the finite-difference monodromy at the settled state has a real multiplier of the same
    /// size for difference steps 1e-8 and 1e-6; the attracting motion is therefore not a
    /// hyperbolic stable orbit, and Newton on the one-period map has nothing smooth to converge
    /// on. Measured 9.98 (growth, 20 periods) and 13.23 (monodromy) at N = 2000, 10.8 and 9.9 at
    /// N = 20000 (the study `study_5dof_flange_sensitivity`); asserted: above 4.
    #[test]
    fn flange_bounded_motion_of_the_5dof_car_expands_about_tenfold_per_period() {
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "5dof")
            .unwrap()
            .compile()
            .unwrap();
        let (v, per, steps) = (25.0, 0.884234, 2000);
        let flow = ModelFlow::new(&model).unwrap();
        let d = flow.dim();
        let n = model.n();
        let (_, row) = super::super::quasilinear::reference_row(&model, None).unwrap();
        let (mut phase, mut refr) = model_functionals(&model, &row);
        phase.resize(d, 0.0);
        refr.resize(d, 0.0);
        let token = CancelToken::default();
        let mut x = vec![0.0; d];
        let &(i, c) = row
            .iter()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap();
        x[i] = 0.0125 / c;
        flow.flow(v, &mut x, 20.0 * per, 20 * steps, &token, None)
            .unwrap();
        // The first period turns the arbitrary direction into the growing one.
        let (growths, _) = period_growth(&flow, v, &x, per, steps, n, 1e-10, 6);
        let logs: Vec<f64> = growths[1..].iter().map(|g| g.ln()).collect();
        let growth = (logs.iter().sum::<f64>() / logs.len() as f64).exp();
        assert!(growth > 4.0, "growth per period {growth}");
        let mut largest = Vec::new();
        for fd in [1e-8, 1e-6] {
            let opts = PeriodicOptions {
                steps_per_period: steps,
                fd_step: fd,
                ..PeriodicOptions::default()
            };
            let shooting = Shooting::new(&flow, phase.clone(), refr.clone(), opts, None).unwrap();
            let (z, w) = shooting.start(&x, per, v).unwrap();
            let (_, jac, locked) = shooting.residual_jacobian(&z, &w).unwrap();
            largest.push(free_multipliers(&jac, &locked, d, v)[0].0);
        }
        assert!(largest[0] > 2.0, "{largest:?}");
        assert!(
            (largest[0] - largest[1]).abs() < 0.1 * largest[0],
            "{largest:?}"
        );
    }

    #[test]
    fn the_turn_through_a_hopf_point_is_not_a_fold() {
        // r' = r(μ − r²): stable cycles r = √μ. Continued from μ = 0.25 towards lower μ, the branch
        // reaches the Hopf point μ = 0 (r → 0), passes x₀ through zero and comes back on the same
        // cycles half a period on, μ rising again: dμ/ds changes sign, but there is no fold.
        let omega = 2.0 * PI;
        let flow = SystemFlow::new(
            |m: f64| {
                Ok(Hopf {
                    mu: m,
                    omega,
                    sub: false,
                })
            },
            0.25,
        )
        .unwrap();
        let opts = PeriodicOptions {
            steps_per_period: 400,
            step: 0.05,
            step_max: 0.1,
            max_points: 40,
            param_min: -0.1,
            param_max: 0.3,
            direction: -1.0,
            parameter_scale: Some(0.1),
            ..PeriodicOptions::default()
        };
        let s = Shooting::new(&flow, vec![0.0, 1.0], vec![1.0, 0.0], opts, None).unwrap();
        let b = s.branch(&[0.5, 0.0], 1.0, 0.25).unwrap();
        let p: Vec<f64> = b.points.iter().map(|o| o.parameter).collect();
        let lowest = (0..p.len()).min_by(|&i, &j| p[i].total_cmp(&p[j])).unwrap();
        assert!(
            lowest > 0 && lowest + 1 < p.len() && p[lowest] < 0.01,
            "the branch did not turn at the Hopf point: {p:?}"
        );
        for o in &b.points {
            let r2 = o.amplitude * o.amplitude;
            assert!((r2 - o.parameter).abs() < 1e-6, "off the cycle: {o:?}");
        }
        assert!(b.folds.is_empty(), "{:?}", b.folds);
    }
}
