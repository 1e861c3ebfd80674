//! Fixed-step integrators for equations of motion with friction (stick/slip) states.
//!
//! The report's nonlinear studies ran on a hybrid (analog/digital) computer (Law & Cooperrider
//! 1981, ch. 2 "Nonlinear Analysis", ch. 5 "Hybrid Computer Analysis"); these integrators replace
//! it. A model implements [`SwitchedSystem`]: a first-order system ẏ = f(t, y; s) whose discrete
//! state s (which friction elements stick, in which direction they slip, where a series slider
//! sits) is frozen during a step and changed only by the system's hooks.
//!
//! Methods ([`Method`]):
//!
//! * [`Method::Rk4`]: the classical fourth-order Runge–Kutta method with the discrete state
//!   updated by inspection after each step ([`SwitchedSystem::end_step`]). Order 4 while the
//!   right-hand side is smooth; a switch inside a step (a slip reaching zero velocity, a break-away)
//!   is seen only at the step's end, so its time is wrong by up to one step and the global error
//!   falls to **order 1** in the step whenever the motion has switches (every cycle of a
//!   friction-damped oscillation does). Memoryless laws with kinks (the viscous band's corners,
//!   the comparator's band edges) also limit it to low order.
//! * [`Method::Rk4Events`]: RK4 with event-exact switching. The system exposes event functions
//!   g_i(t, y) ([`SwitchedSystem::events`]) that stay non-negative while its discrete state
//!   persists. When some g_i goes from positive to negative over a step, the crossing θ ∈ (0, 1]
//!   of the step is found by the Illinois variant of regula falsi, each trial re-integrating one
//!   RK4 sub-step of length θ·h from the step's start (no interpolation), until successive
//!   iterates agree to 1e-13 of the step (typically 3–8 trials);
//!   the step is split there, [`SwitchedSystem::on_event`] switches the state (together with any
//!   other event function that crossed at the same instant, as symmetric elements do), and the
//!   rest of the step is integrated (and checked) again. Each piece is then smooth, so the method keeps
//!   **order 4** through stick/slip transitions of the slider. It degrades where events cannot be
//!   separated: two crossings of one event function inside a step (a slip that reverses and
//!   re-reverses) are missed, and after [`FixedStep::max_events_per_step`] events in one step (a
//!   chattering or Zeno-like sequence) the remainder is taken as a plain RK4 step.
//! * [`Method::SemiImplicitEuler`]: the semi-implicit (symplectic) Euler method with the same
//!   event-exact switching, for second-order systems laid out as \[q, v, others\]
//!   ([`SwitchedSystem::second_order_states`]): with d = f(t, y), v ← v + h·d_v, then
//!   q ← q + h·v (the new velocity), others ← others + h·d. One right-hand side per step, and an
//!   event-location trial costs no further right-hand side (it reuses d). **Order 1**; for an
//!   undamped oscillator it keeps the energy bounded (no amplitude drift) where explicit Euler
//!   grows; the turning-point amplitude of a symmetric oscillation even converges at second order
//!   (it is conjugate to Störmer–Verlet there). Stable for h²·ω² + 2h·c/m ≤ 4 on
//!   m·ẍ + c·ẋ + k·x = 0 ([`sie_stable_step`]). Use it for long, cheap runs, RK4 with events for
//!   accuracy per unit of work.
//!
//! Event location also degrades at a crossing that starts exactly at g = 0: a switch has just
//! happened there (a slider breaking away starts with zero velocity and zero net force), so the
//! locator ignores it and leaves round-off to the step-end inspection.
//!
//! All methods are explicit: the step must stay inside the method's stability region for the
//! stiffest linear behaviour of the system (RK4: |R(hλ)| ≤ 1 with
//! R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, about h·|λ| ≤ 2.785 on the negative real axis and 2.828 on
//! the imaginary axis, [`rk4_stable_step`]). A system reports its limit through
//! [`SwitchedSystem::max_stable_step`] and [`Integrator::new`] refuses a larger step (the viscous
//! band's damping F/v_b is what usually sets it).
//!
//! Runs are deterministic (no threads, no randomness, the same floating-point operations for the
//! same inputs), allocate nothing per step (work arrays live in the [`Integrator`], or on the stack
//! for systems of up to [`Integrator::FIXED_SIZE_LIMIT`] states), and poll a
//! [`CancelToken`] between chunks of [`FixedStep::chunk_steps`] steps. On cancellation the state
//! slice holds the last completed step and the observer keeps every sample it received.

pub mod adaptive;
pub use adaptive::{AdaptiveSettings, AdaptiveStats, DormandPrince};

use crate::cancel::CancelToken;
use crate::error::{CoreError, Result};

/// Integration method; see the module documentation for orders and limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Classical RK4, discrete states updated after each step (order 4 smooth, 1 with switches).
    Rk4,
    /// RK4 with event-exact switching (order 4 through slider stick/slip transitions).
    Rk4Events,
    /// Semi-implicit (symplectic) Euler with event-exact switching: one right-hand side per step,
    /// order 1; needs [`SwitchedSystem::second_order_states`].
    SemiImplicitEuler,
}

impl Method {
    /// Stable name: `"rk4"` or `"rk4-events"`.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Rk4Events => "rk4-events",
            Method::SemiImplicitEuler => "semi-implicit-euler",
        }
    }

    /// Parse a [`Method::name`].
    pub fn from_name(name: &str) -> Option<Method> {
        match name {
            "rk4" => Some(Method::Rk4),
            "rk4-events" => Some(Method::Rk4Events),
            "semi-implicit-euler" => Some(Method::SemiImplicitEuler),
            _ => None,
        }
    }

    /// The global order of accuracy for smooth right-hand sides.
    pub const fn order(self) -> u32 {
        match self {
            Method::Rk4 | Method::Rk4Events => 4,
            Method::SemiImplicitEuler => 1,
        }
    }

    /// Whether the method locates events (switches inside a step).
    pub const fn locates_events(self) -> bool {
        !matches!(self, Method::Rk4)
    }
}

/// A first-order system with discrete friction states, as the integrators see it.
///
/// The continuous state y has [`SwitchedSystem::dim`] entries. The discrete state lives inside the
/// implementing type and must stay fixed during [`SwitchedSystem::rhs`] and
/// [`SwitchedSystem::events`] (both take `&self`); only the hooks change it.
pub trait SwitchedSystem {
    /// Number of continuous states.
    fn dim(&self) -> usize;

    /// Number of event functions (0 for a system without located events).
    fn event_count(&self) -> usize {
        0
    }

    /// Write ẏ = f(t, y) into `dydt` (length [`SwitchedSystem::dim`]), with the discrete state
    /// frozen. Must not allocate.
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]);

    /// Write the event functions g_i(t, y) into `values` (length
    /// [`SwitchedSystem::event_count`]). Each stays ≥ 0 while the discrete state persists and
    /// crosses below zero at a switch; only a crossing from g > 0 is located (a state that starts
    /// at g = 0 or below is left to the inspection in [`SwitchedSystem::end_step`]), so a switch
    /// should leave its new event function ≥ 0 (a slider that sticks or reverses has g = 0 or
    /// more with its relative velocity set to zero).
    fn events(&self, _t: f64, _y: &[f64], _values: &mut [f64]) {}

    /// Event `index` was located at time `t` with state `y`: switch the discrete state, and adjust
    /// `y` where the switch demands it (a sticking element's relative velocity set to zero).
    fn on_event(&mut self, _index: usize, _t: f64, _y: &mut [f64]) {}

    /// Called once at the start of a run (to make the initial discrete state consistent with `y`)
    /// and after every completed step at its end time `t`: commit element memories (a series
    /// slider's position) and, when `inspect` is true, update discrete states by inspection (the
    /// only switching [`Method::Rk4`] does), adjusting `y` where a switch demands it. `inspect` is
    /// false only after a step of an event-locating method that ended with every event function
    /// ≥ 0, where an inspection consistent with [`SwitchedSystem::events`] finds nothing to switch.
    fn end_step(&mut self, _t: f64, _y: &mut [f64], _inspect: bool) {}

    /// The number n of configuration states of a second-order system laid out as
    /// y = \[q₀ … q_{n−1}, v₀ … v_{n−1}, further states\], with q̇_i = v_i exactly (0, the default,
    /// for a system without that layout). [`Method::SemiImplicitEuler`] needs n > 0.
    fn second_order_states(&self) -> usize {
        0
    }

    /// The largest stable step of `method` for this system \[s\], or `None` if the system gives no
    /// limit.
    fn max_stable_step(&self, _method: Method) -> Option<f64> {
        None
    }
}

/// Where a sample handed to an [`Observer`] comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sample {
    /// The initial state.
    Start,
    /// The end of a completed step (after [`SwitchedSystem::end_step`]).
    Step,
    /// A located event, after [`SwitchedSystem::on_event`] (methods that locate events).
    Event,
}

/// Receives the samples of a run. Implemented for closures `FnMut(Sample, f64, &[f64], &S)`.
pub trait Observer<S: ?Sized> {
    /// A sample of kind `kind` at time `t` \[s\] with state `y` and the system (for its discrete
    /// state).
    fn sample(&mut self, kind: Sample, t: f64, y: &[f64], system: &S);
}

impl<S: ?Sized, F: FnMut(Sample, f64, &[f64], &S)> Observer<S> for F {
    #[inline]
    fn sample(&mut self, kind: Sample, t: f64, y: &[f64], system: &S) {
        self(kind, t, y, system)
    }
}

/// An observer that ignores every sample.
#[derive(Debug, Clone, Copy, Default)]
pub struct Discard;

impl<S: ?Sized> Observer<S> for Discard {
    #[inline]
    fn sample(&mut self, _kind: Sample, _t: f64, _y: &[f64], _system: &S) {}
}

/// Settings of a fixed-step run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedStep {
    /// The method.
    pub method: Method,
    /// The step h \[s\].
    pub step: f64,
    /// Steps between cancellation polls and finiteness checks (default 4096).
    pub chunk_steps: usize,
    /// Located events allowed in one step before the rest of the step is taken without event
    /// location (default 16).
    pub max_events_per_step: usize,
}

impl FixedStep {
    /// Settings with the given method and step h > 0 \[s\] and the default chunk and event limits.
    pub fn new(method: Method, step: f64) -> Result<Self> {
        if !(step.is_finite() && step > 0.0) {
            return Err(CoreError::InvalidInput {
                name: "step",
                value: step,
                reason: "must be positive and finite",
            });
        }
        Ok(Self {
            method,
            step,
            chunk_steps: 4096,
            max_events_per_step: 16,
        })
    }
}

/// Counts of a completed run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunStats {
    /// Steps completed.
    pub steps: usize,
    /// Events located and handled.
    pub events: usize,
    /// RK4 sub-steps spent locating events.
    pub location_substeps: usize,
}

/// A fixed-step integrator with its work arrays, reusable for many runs of same-sized systems.
///
/// Systems of up to [`Integrator::FIXED_SIZE_LIMIT`] states run on stack arrays of their exact
/// size (the loops unroll and the state can stay in registers); larger ones on the heap arrays
/// made once in [`Integrator::new`].
#[derive(Debug, Clone)]
pub struct Integrator {
    settings: FixedStep,
    dim: usize,
    events: usize,
    second_order: usize,
    work: Work<Vec<f64>>,
    g0: Vec<f64>,
    g1: Vec<f64>,
    gt: Vec<f64>,
}

/// A work array: a heap vector, or a stack array of a fixed size.
trait Buffer: AsRef<[f64]> + AsMut<[f64]> + Sized {
    /// Whether loops over it must be kept scalar (see [`scalar_barrier`]).
    const SCALAR: bool;

    /// Run `f` on `work` where `f` is not inlined: stack arrays are handed over as a copy, so
    /// that their address never escapes the step loop and the compiler can keep them in
    /// registers; heap arrays directly.
    fn detached<R>(work: &mut Work<Self>, f: impl FnOnce(&mut Work<Self>) -> R) -> R;
}

impl Buffer for Vec<f64> {
    const SCALAR: bool = true;

    fn detached<R>(work: &mut Work<Self>, f: impl FnOnce(&mut Work<Self>) -> R) -> R {
        f(work)
    }
}

impl<const N: usize> Buffer for [f64; N] {
    const SCALAR: bool = false;

    #[inline(always)]
    fn detached<R>(work: &mut Work<Self>, f: impl FnOnce(&mut Work<Self>) -> R) -> R {
        let mut copy = *work;
        let out = f(&mut copy);
        *work = copy;
        out
    }
}

/// The state and stage arrays of a run.
#[derive(Debug, Clone, Copy, Default)]
struct Work<B> {
    /// The current state.
    cur: B,
    /// The end of a trial step.
    trial: B,
    /// The stage derivatives k1..k4.
    k: [B; 4],
    /// A stage state.
    stage: B,
}

impl<const N: usize> Work<[f64; N]> {
    fn new() -> Self {
        Self {
            cur: [0.0; N],
            trial: [0.0; N],
            k: [[0.0; N]; 4],
            stage: [0.0; N],
        }
    }
}

impl Integrator {
    /// The largest system (number of states) that runs on fixed-size stack arrays.
    pub const FIXED_SIZE_LIMIT: usize = 8;

    /// An integrator for `system` with `settings`; fails if the step exceeds the system's
    /// stability limit ([`CoreError::StepTooLarge`]) or the system has no states.
    pub fn new<S: SwitchedSystem + ?Sized>(settings: FixedStep, system: &S) -> Result<Self> {
        let settings = FixedStep::new(settings.method, settings.step).map(|s| FixedStep {
            chunk_steps: settings.chunk_steps.max(1),
            max_events_per_step: settings.max_events_per_step,
            ..s
        })?;
        let dim = system.dim();
        if dim == 0 {
            return Err(CoreError::InvalidModel("the system has no states".into()));
        }
        if let Some(limit) = system.max_stable_step(settings.method) {
            if settings.step > limit {
                return Err(CoreError::StepTooLarge {
                    step: settings.step,
                    limit,
                    method: settings.method.name(),
                });
            }
        }
        let events = system.event_count();
        let second_order = system.second_order_states();
        if 2 * second_order > dim {
            return Err(CoreError::InvalidModel(format!(
                "{second_order} configuration states and their velocities do not fit in {dim} states"
            )));
        }
        if settings.method == Method::SemiImplicitEuler && second_order == 0 {
            return Err(CoreError::InvalidModel(
                "semi-implicit Euler needs a second-order system (second_order_states > 0)".into(),
            ));
        }
        let heap = dim > Self::FIXED_SIZE_LIMIT;
        let v = || if heap { vec![0.0; dim] } else { Vec::new() };
        Ok(Self {
            settings,
            dim,
            events,
            second_order,
            work: Work {
                cur: v(),
                trial: v(),
                k: [v(), v(), v(), v()],
                stage: v(),
            },
            g0: vec![0.0; events],
            g1: vec![0.0; events],
            gt: vec![0.0; events],
        })
    }

    /// The settings.
    pub fn settings(&self) -> &FixedStep {
        &self.settings
    }

    /// Integrate `steps` steps from time `t0` \[s\] and state `y` (updated in place), handing every
    /// sample to `observer`. Returns the counts, or [`CoreError::Cancelled`] (with `y` at the last
    /// completed step) when `cancel` is set, or [`CoreError::NonFinite`] if the state stops being
    /// finite.
    pub fn run<S, O>(
        &mut self,
        system: &mut S,
        t0: f64,
        y: &mut [f64],
        steps: usize,
        cancel: &CancelToken,
        observer: &mut O,
    ) -> Result<RunStats>
    where
        S: SwitchedSystem + ?Sized,
        O: Observer<S> + ?Sized,
    {
        check_sizes(self.dim, self.events, system, y)?;
        if !t0.is_finite() {
            return Err(CoreError::InvalidInput {
                name: "t0",
                value: t0,
                reason: "must be finite",
            });
        }
        if let Some(bad) = y.iter().find(|v| !v.is_finite()) {
            return Err(CoreError::InvalidInput {
                name: "initial_state",
                value: *bad,
                reason: "must be finite",
            });
        }
        // Fixed sizes (and, for semi-implicit Euler, a fixed layout) let the loops unroll.
        macro_rules! fixed {
            ($n:literal, $m:expr) => {{
                let mut work = Work::<[f64; $n]>::new();
                self.run_with::<S, O, [f64; $n], { $m }>(
                    &mut work, system, t0, y, steps, cancel, observer,
                )
            }};
        }
        const ANY: usize = usize::MAX;
        let layout = if self.settings.method == Method::SemiImplicitEuler {
            self.second_order
        } else {
            ANY
        };
        match (self.dim, layout) {
            (2, 1) => fixed!(2, 1),
            (3, 1) => fixed!(3, 1),
            (4, 1) => fixed!(4, 1),
            (4, 2) => fixed!(4, 2),
            (5, 1) => fixed!(5, 1),
            (5, 2) => fixed!(5, 2),
            (6, 1) => fixed!(6, 1),
            (6, 2) => fixed!(6, 2),
            (6, 3) => fixed!(6, 3),
            (1, _) => fixed!(1, ANY),
            (2, _) => fixed!(2, ANY),
            (3, _) => fixed!(3, ANY),
            (4, _) => fixed!(4, ANY),
            (5, _) => fixed!(5, ANY),
            (6, _) => fixed!(6, ANY),
            (7, _) => fixed!(7, ANY),
            (8, _) => fixed!(8, ANY),
            _ => {
                let mut work = std::mem::take(&mut self.work);
                let out = self.run_with::<S, O, Vec<f64>, ANY>(
                    &mut work, system, t0, y, steps, cancel, observer,
                );
                self.work = work;
                out
            }
        }
    }

    /// [`Integrator::run`] on the work arrays `work` (arguments checked); `M` is the number of
    /// configuration states when fixed at compile time, `usize::MAX` otherwise.
    #[allow(clippy::too_many_arguments)]
    fn run_with<S, O, B, const M: usize>(
        &mut self,
        work: &mut Work<B>,
        system: &mut S,
        t0: f64,
        y: &mut [f64],
        steps: usize,
        cancel: &CancelToken,
        observer: &mut O,
    ) -> Result<RunStats>
    where
        S: SwitchedSystem + ?Sized,
        O: Observer<S> + ?Sized,
        B: Buffer,
    {
        let h = self.settings.step;
        let mut stats = RunStats::default();
        copy_small::<B>(y, work.cur.as_mut());
        // Make the initial discrete state consistent (a slider stuck against a holding force
        // above break-out starts slipping) before anything is sampled.
        system.end_step(t0, work.cur.as_mut(), true);
        observer.sample(Sample::Start, t0, work.cur.as_ref(), system);
        let use_events = self.settings.method.locates_events() && self.events > 0;
        let mut n = 0usize;
        let outcome = loop {
            if n >= steps {
                break Ok(stats);
            }
            if cancel.is_cancelled() {
                break Err(CoreError::Cancelled { completed: n });
            }
            let chunk_end = steps.min(n + self.settings.chunk_steps);
            while n < chunk_end {
                let t = t0 + n as f64 * h;
                let t_end = t0 + (n + 1) as f64 * h;
                let inspect = if use_events {
                    !self.event_step::<S, O, B, M>(work, system, t, t_end, &mut stats, observer)
                } else {
                    system.rhs(t, work.cur.as_ref(), work.k[0].as_mut());
                    self.advance::<S, B, M>(work, system, t, h);
                    std::mem::swap(&mut work.cur, &mut work.trial);
                    true
                };
                n += 1;
                system.end_step(t_end, work.cur.as_mut(), inspect);
                observer.sample(Sample::Step, t_end, work.cur.as_ref(), system);
            }
            stats.steps = n;
            if let Some(bad) = work.cur.as_ref().iter().find(|v| !v.is_finite()) {
                break Err(CoreError::NonFinite {
                    time: t0 + n as f64 * h,
                    value: *bad,
                });
            }
        };
        copy_small::<B>(work.cur.as_ref(), y);
        outcome
    }

    /// One step with event location from `t` to `t_end` (the state in `work.cur`). Returns
    /// whether it ended with every event function ≥ 0 (so no inspection is needed).
    #[inline(always)]
    fn event_step<S, O, B, const M: usize>(
        &mut self,
        work: &mut Work<B>,
        system: &mut S,
        t: f64,
        t_end: f64,
        stats: &mut RunStats,
        observer: &mut O,
    ) -> bool
    where
        S: SwitchedSystem + ?Sized,
        O: Observer<S> + ?Sized,
        B: Buffer,
    {
        // The common case inline: no event function goes negative over the step.
        let hr = t_end - t;
        system.rhs(t, work.cur.as_ref(), work.k[0].as_mut());
        self.advance::<S, B, M>(work, system, t, hr);
        system.events(t_end, work.trial.as_ref(), &mut self.g1);
        if self.g1.iter().all(|&g| g >= 0.0) {
            std::mem::swap(&mut work.cur, &mut work.trial);
            return true;
        }
        B::detached(work, |w| {
            self.split_step::<S, O, B, M>(w, system, t, t_end, stats, observer)
        })
    }

    /// [`Integrator::event_step`] when an event function went negative: locate, switch, and
    /// integrate the rest of the step, repeatedly.
    #[inline(never)]
    fn split_step<S, O, B, const M: usize>(
        &mut self,
        work: &mut Work<B>,
        system: &mut S,
        mut t: f64,
        t_end: f64,
        stats: &mut RunStats,
        observer: &mut O,
    ) -> bool
    where
        S: SwitchedSystem + ?Sized,
        O: Observer<S> + ?Sized,
        B: Buffer,
    {
        let mut handled = 0usize;
        loop {
            let hr = t_end - t;
            if hr <= 0.0 {
                return false;
            }
            system.rhs(t, work.cur.as_ref(), work.k[0].as_mut());
            self.advance::<S, B, M>(work, system, t, hr);
            if handled >= self.settings.max_events_per_step {
                std::mem::swap(&mut work.cur, &mut work.trial);
                return false;
            }
            system.events(t_end, work.trial.as_ref(), &mut self.g1);
            // The start values are needed only when something went negative (rarely).
            if self.g1.iter().all(|&g| g >= 0.0) {
                std::mem::swap(&mut work.cur, &mut work.trial);
                return true;
            }
            system.events(t, work.cur.as_ref(), &mut self.g0);
            // Earliest crossing among the event functions that went negative.
            let mut first: Option<(usize, f64)> = None;
            for i in 0..self.events {
                let (ga, gb) = (self.g0[i], self.g1[i]);
                // Only a crossing from g > 0 counts. A start with g < 0 (an inconsistent
                // state) is left to the inspection in `end_step`, and so is a start at g = 0:
                // a switch that has just happened there (a slider breaking away starts slipping
                // with zero velocity and zero net force) must not be undone by round-off.
                if !(ga > 0.0 && gb < 0.0) {
                    continue;
                }
                let (theta, substeps) = self.locate::<S, B, M>(work, system, t, hr, i, ga, gb);
                stats.location_substeps += substeps;
                if first.is_none_or(|(_, th)| theta < th) {
                    first = Some((i, theta));
                }
            }
            let Some((index, theta)) = first else {
                std::mem::swap(&mut work.cur, &mut work.trial);
                return false;
            };
            if theta > 0.0 {
                self.advance::<S, B, M>(work, system, t, theta * hr);
                std::mem::swap(&mut work.cur, &mut work.trial);
                t = if theta >= 1.0 { t_end } else { t + theta * hr };
            }
            // Simultaneous events (symmetric elements switching together) are handled together:
            // every other event function that was positive at the start and is at or below the
            // located one's value here switches too, before anything moves on.
            system.events(t, work.cur.as_ref(), &mut self.gt);
            let level = self.gt[index].max(0.0);
            for i in 0..self.events {
                if i == index || (self.g0[i] > 0.0 && self.gt[i] <= level) {
                    system.on_event(i, t, work.cur.as_mut());
                    handled += 1;
                    stats.events += 1;
                }
            }
            observer.sample(Sample::Event, t, work.cur.as_ref(), system);
        }
    }

    /// One step of length `h` of the method from (`t`, `work.cur`) into `work.trial`, with
    /// k1 = f(t, cur) already in `work.k[0]`.
    #[inline(always)]
    fn advance<S, B, const M: usize>(&self, work: &mut Work<B>, system: &S, t: f64, h: f64)
    where
        S: SwitchedSystem + ?Sized,
        B: Buffer,
    {
        let Work {
            cur,
            trial,
            k,
            stage,
        } = work;
        match self.settings.method {
            Method::Rk4 | Method::Rk4Events => rk4_from_k1(
                system,
                t,
                h,
                cur.as_ref(),
                k,
                stage.as_mut(),
                trial.as_mut(),
            ),
            Method::SemiImplicitEuler => sie_from_k1::<B>(
                if M == usize::MAX {
                    self.second_order
                } else {
                    M
                },
                h,
                cur.as_ref(),
                k[0].as_ref(),
                trial.as_mut(),
            ),
        }
    }

    /// Locate the crossing of event `index` inside the step of length `hr` from `t`, where it
    /// goes from `ga` ≥ 0 to `gb` < 0: Illinois regula falsi on the step fraction θ, each trial a
    /// sub-step of the method from the step's start (k1 in `work.k[0]`), until successive
    /// iterates agree to 1e-13 (or the bracket closes to 1e-13, or g = 0). Returns the last
    /// iterate θ, within about 1e-13 of the crossing (the handler may see g slightly below zero,
    /// which a switch has to tolerate), and the number of sub-steps taken.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn locate<S, B, const M: usize>(
        &mut self,
        work: &mut Work<B>,
        system: &S,
        t: f64,
        hr: f64,
        index: usize,
        ga: f64,
        gb: f64,
    ) -> (f64, usize)
    where
        S: SwitchedSystem + ?Sized,
        B: Buffer,
    {
        let (mut a, mut fa, mut b, mut fb) = (0.0, ga, 1.0, gb);
        let mut side = 0i8;
        let mut substeps = 0usize;
        let mut previous = f64::NAN;
        let mut theta = 1.0;
        for _ in 0..100 {
            theta = (a * fb - b * fa) / (fb - fa);
            if !(theta > a && theta < b) {
                theta = 0.5 * (a + b);
            }
            self.advance::<S, B, M>(work, system, t, theta * hr);
            substeps += 1;
            system.events(t + theta * hr, work.trial.as_ref(), &mut self.gt);
            let g = self.gt[index];
            if g < 0.0 {
                b = theta;
                fb = g;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            } else {
                a = theta;
                fa = g;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            }
            // Converged when the iterates stop moving, the bracket is closed or g is zero.
            if (theta - previous).abs() <= 1e-13 || b - a <= 1e-13 || g == 0.0 {
                break;
            }
            previous = theta;
        }
        (theta, substeps)
    }
}

/// One RK4 step of length `h` from (`t`, `y0`) with k1 = f(t, y0) already in `k[0]`, into `out`.
#[inline(always)]
/// The integrator was built for `dim` states and `events` event functions: refuse a system or a
/// state of other sizes (shared by the fixed-step and the adaptive integrators).
pub(crate) fn check_sizes<S: SwitchedSystem + ?Sized>(
    dim: usize,
    events: usize,
    system: &S,
    y: &[f64],
) -> Result<()> {
    if system.dim() != dim || system.event_count() != events {
        return Err(CoreError::InvalidModel(format!(
            "integrator built for {} states and {} events, system has {} and {}",
            dim,
            events,
            system.dim(),
            system.event_count()
        )));
    }
    if y.len() != dim {
        return Err(CoreError::InvalidModel(format!(
            "state has {} entries, the system {}",
            y.len(),
            dim
        )));
    }
    Ok(())
}

fn rk4_from_k1<S: SwitchedSystem + ?Sized, B: Buffer>(
    system: &S,
    t: f64,
    h: f64,
    y0: &[f64],
    k: &mut [B; 4],
    stage: &mut [f64],
    out: &mut [f64],
) {
    let [k1, k2, k3, k4] = k;
    let n = y0.len();
    let (k1, k2, k3, k4) = (
        &mut k1.as_mut()[..n],
        &mut k2.as_mut()[..n],
        &mut k3.as_mut()[..n],
        &mut k4.as_mut()[..n],
    );
    let (stage, out) = (&mut stage[..n], &mut out[..n]);
    let half = 0.5 * h;
    for i in 0..n {
        stage[i] = y0[i] + half * k1[i];
        scalar_barrier::<B>();
    }
    system.rhs(t + half, stage, k2);
    for i in 0..n {
        stage[i] = y0[i] + half * k2[i];
        scalar_barrier::<B>();
    }
    system.rhs(t + half, stage, k3);
    for i in 0..n {
        stage[i] = y0[i] + h * k3[i];
        scalar_barrier::<B>();
    }
    system.rhs(t + h, stage, k4);
    let sixth = h / 6.0;
    for i in 0..n {
        out[i] = y0[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        scalar_barrier::<B>();
    }
}

/// One semi-implicit Euler step of length `h` from `y0` with d = f(t, y0) in `k1`, for the layout
/// \[q (n), v (n), others\].
#[inline(always)]
fn sie_from_k1<B: Buffer>(n: usize, h: f64, y0: &[f64], k1: &[f64], out: &mut [f64]) {
    let dim = y0.len();
    let (k1, out) = (&k1[..dim], &mut out[..dim]);
    for i in n..dim {
        out[i] = y0[i] + h * k1[i];
        scalar_barrier::<B>();
    }
    for i in 0..n {
        out[i] = y0[i] + h * out[n + i];
        scalar_barrier::<B>();
    }
}

/// Copy a state between the caller's slice and a work array.
#[inline]
fn copy_small<B: Buffer>(from: &[f64], to: &mut [f64]) {
    for (t, &f) in to.iter_mut().zip(from) {
        *t = f;
        scalar_barrier::<B>();
    }
}

/// Keeps the loops over heap work arrays scalar. A right-hand side writes its derivatives one
/// 8-byte store at a time; a vectorised loop reading them back with 16-byte loads right after
/// defeats the CPU's store-to-load forwarding and stalls at every stage (measured: about a
/// third of the step time of a four-state system). The fence emits no instruction; it only
/// stops the compiler from merging the iterations' memory accesses. Fixed-size stack arrays need
/// no barrier: their loops unroll and their values stay in registers.
#[inline(always)]
fn scalar_barrier<B: Buffer>() {
    if B::SCALAR {
        std::sync::atomic::compiler_fence(std::sync::atomic::Ordering::SeqCst);
    }
}

/// The largest step h \[s\] for which RK4 is stable, |R(h·λ)| ≤ 1 on all of (0, h], for the
/// eigenvalue λ = `re` + i·`im` \[1/s\]. Infinite for λ = 0 or Re λ > 0 (a growing mode, which no
/// step makes decay).
pub fn rk4_stable_step(re: f64, im: f64) -> f64 {
    rk4_stable_step_from(re, im, 0)
}

/// [`rk4_stable_step`] with its scan of h·|λ| in steps of 1e-3 started at `skip`·1e-3 instead of
/// 0: bit for bit the same result whenever the first exit from the region lies beyond that (for
/// Re λ ≤ 0 it lies at h·|λ| ≥ 2.6155, so `skip` = 2600 is safe), in a seventh of the polynomial
/// evaluations (the step check's many eigenvalues).
pub fn rk4_stable_step_from(re: f64, im: f64, skip: usize) -> f64 {
    let modulus = re.hypot(im);
    if modulus == 0.0 || re > 0.0 || !modulus.is_finite() {
        return f64::INFINITY;
    }
    let growth = |h: f64| {
        let (zr, zi) = (h * re, h * im);
        // R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 by Horner's rule in complex arithmetic.
        let (mut pr, mut pi) = (1.0 / 24.0, 0.0);
        for c in [1.0 / 6.0, 0.5, 1.0, 1.0] {
            let (nr, ni) = (pr * zr - pi * zi + c, pr * zi + pi * zr);
            pr = nr;
            pi = ni;
        }
        pr.hypot(pi)
    };
    // Scan in small increments of h·|λ| up to 3 (beyond every point of the region), then bisect.
    let dz = 1e-3 / modulus;
    let mut lo = skip as f64 * dz;
    for i in skip + 1..=3000 {
        let h = i as f64 * dz;
        if growth(h) > 1.0 + 1e-12 {
            let mut hi = h;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if growth(mid) > 1.0 + 1e-12 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return lo;
        }
        lo = h;
    }
    lo
}

/// The largest stable step of the semi-implicit Euler method on m·ẍ + c·ẋ + k·x = 0 (with
/// ω² = k/m): the root of h²·ω² + 2h·c/m = 4 \[s\]; 2m/c without stiffness, infinite without
/// either.
pub fn sie_stable_step(mass: f64, damping: f64, stiffness: f64) -> f64 {
    let (w2, g) = (stiffness / mass, damping / mass);
    if w2 > 0.0 {
        (-g + (g * g + 4.0 * w2).sqrt()) / w2
    } else if g > 0.0 {
        2.0 / g
    } else {
        f64::INFINITY
    }
}

/// Eigenvalue of m·s² + c·s + k = 0 with the largest modulus, as (re, im) \[1/s\].
pub fn oscillator_eigenvalue(mass: f64, damping: f64, stiffness: f64) -> (f64, f64) {
    let a = -damping / (2.0 * mass);
    let disc = a * a - stiffness / mass;
    if disc >= 0.0 {
        (a - disc.sqrt(), 0.0)
    } else {
        (a, (-disc).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẏ = A·y for the harmonic oscillator, exact solution (cos t, −sin t).
    struct Harmonic;
    impl SwitchedSystem for Harmonic {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = y[1];
            d[1] = -y[0];
        }
        fn max_stable_step(&self, _m: Method) -> Option<f64> {
            Some(rk4_stable_step(0.0, 1.0))
        }
    }

    fn harmonic_error(h: f64) -> f64 {
        let steps = (10.0 / h).round() as usize;
        let settings = FixedStep::new(Method::Rk4, 10.0 / steps as f64).expect("valid");
        let mut sys = Harmonic;
        let mut it = Integrator::new(settings, &sys).expect("valid");
        let mut y = [1.0, 0.0];
        it.run(
            &mut sys,
            0.0,
            &mut y,
            steps,
            &CancelToken::new(),
            &mut Discard,
        )
        .expect("runs");
        (y[0] - 10f64.cos()).hypot(y[1] + 10f64.sin())
    }

    #[test]
    fn rk4_is_fourth_order_on_smooth_problems() {
        let e1 = harmonic_error(0.1);
        let e2 = harmonic_error(0.05);
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.1, "order {order}");
    }

    #[test]
    fn stability_limits_match_known_values() {
        // Negative real axis: 2.7852935; imaginary axis: 2√2.
        assert!((rk4_stable_step(-1.0, 0.0) - 2.785_293_5).abs() < 1e-6);
        assert!((rk4_stable_step(0.0, 1.0) - 8f64.sqrt()).abs() < 1e-6);
        assert!(rk4_stable_step(1.0, 0.0).is_infinite());
        let (re, im) = oscillator_eigenvalue(2.0, 0.0, 8.0);
        assert!(re.abs() < 1e-15 && (im - 2.0).abs() < 1e-15);
    }

    #[test]
    fn refuses_unstable_steps_and_bad_input() {
        let sys = Harmonic;
        let too_big = FixedStep::new(Method::Rk4, 2.9).expect("valid");
        assert!(matches!(
            Integrator::new(too_big, &sys),
            Err(CoreError::StepTooLarge { .. })
        ));
        assert!(FixedStep::new(Method::Rk4, 0.0).is_err());
        assert!(FixedStep::new(Method::Rk4, f64::NAN).is_err());
        let mut it =
            Integrator::new(FixedStep::new(Method::Rk4, 0.1).expect("valid"), &sys).expect("valid");
        let mut sys = Harmonic;
        let mut y = [f64::NAN, 0.0];
        assert!(it
            .run(&mut sys, 0.0, &mut y, 3, &CancelToken::new(), &mut Discard)
            .is_err());
        let mut short = [0.0];
        assert!(it
            .run(
                &mut sys,
                0.0,
                &mut short,
                3,
                &CancelToken::new(),
                &mut Discard
            )
            .is_err());
    }

    #[test]
    fn cancellation_keeps_completed_chunks() {
        let mut sys = Harmonic;
        let mut settings = FixedStep::new(Method::Rk4, 0.01).expect("valid");
        settings.chunk_steps = 10;
        let mut it = Integrator::new(settings, &sys).expect("valid");
        let token = CancelToken::new();
        let mut seen = 0usize;
        let t2 = token.clone();
        let mut obs = |_k: Sample, _t: f64, _y: &[f64], _s: &Harmonic| {
            seen += 1;
            if seen == 25 {
                t2.cancel();
            }
        };
        let mut y = [1.0, 0.0];
        let r = it.run(&mut sys, 0.0, &mut y, 1000, &token, &mut obs);
        // Cancelled at the poll after the chunk in which the 25th sample arrived.
        assert_eq!(r, Err(CoreError::Cancelled { completed: 30 }));
        assert!(
            (y[0] - 0.3f64.cos()).abs() < 1e-9,
            "state at the last completed step"
        );
    }

    /// A ball falling onto a "floor" event: g = y, the handler reverses the velocity.
    struct Bounce;
    impl SwitchedSystem for Bounce {
        fn dim(&self) -> usize {
            2
        }
        fn event_count(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = y[1];
            d[1] = -1.0;
        }
        fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
            g[0] = y[0];
        }
        fn on_event(&mut self, _i: usize, _t: f64, y: &mut [f64]) {
            y[1] = -y[1];
        }
    }

    #[test]
    fn events_are_located_to_round_off() {
        // From height 1 at rest the ball lands at t = √2 and is back at the top at 2√2.
        let mut sys = Bounce;
        let settings = FixedStep::new(Method::Rk4Events, 0.1).expect("valid");
        let mut it = Integrator::new(settings, &sys).expect("valid");
        let mut y = [1.0, 0.0];
        let mut event_times = Vec::new();
        let mut obs = |k: Sample, t: f64, _y: &[f64], _s: &Bounce| {
            if k == Sample::Event {
                event_times.push(t);
            }
        };
        let stats = it
            .run(&mut sys, 0.0, &mut y, 50, &CancelToken::new(), &mut obs)
            .expect("runs");
        assert_eq!(stats.events, 2);
        assert!((event_times[0] - 2f64.sqrt()).abs() < 1e-12);
        assert!((event_times[1] - 3.0 * 2f64.sqrt()).abs() < 1e-12);
        // At t = 5: 5 − 3√2 after the second bounce, rising with speed √2 and decelerating.
        let s = 5.0 - 3.0 * 2f64.sqrt();
        assert!((y[0] - (2f64.sqrt() * s - 0.5 * s * s)).abs() < 1e-12);
    }
}
