//! Nonlinear time-domain runs of a compiled model: the digital replacement of the report's hybrid
//! computer (Law & Cooperrider 1981, ch. 2 "Nonlinear Analysis", ch. 5 "Hybrid Computer
//! Analysis").
//!
//! A [`RunSpec`] says what to run: a speed profile ([`SpeedProfile`]: constant, ramp, steps), the
//! duration, the fixed step and method of [`crate::integrate`], an initial state and disturbances
//! of any DOF, prescribed forces over time windows ([`Forcer`], the report's hydraulic truck
//! forcer: a torque between truck and car body held, then released), a dither of the friction
//! break-outs ([`Dither`], the report's "Suspension Dither": a sinusoidal variation of every
//! break-out), sampled track irregularities ([`TrackSamples`]: alignment, cross-level and gauge,
//! interpolated linearly at each wheelset's own track position, so a wheelset a distance d
//! behind the leading one sees the input d/V later), the output decimation and the derailment
//! checks ([`EventSettings`]). [`simulate`] integrates the [`ModelSystem`] and returns a
//! [`RunResult`]: time histories of every DOF (displacements and velocities), every element force,
//! each wheel's contact quantities ([`WHEEL_CHANNELS`]), the speed and the travelled distance, the
//! events, and the step and method used.
//!
//! **Events** are checked at every recorded sample (every `decimation` steps):
//! * Nadal's limit: a wheel's L/V above (tan δ − μ)/(1 + μ·tan δ) (δ the flange angle, μ the
//!   friction coefficient of [`EventSettings`]) for at least `nadal_time` \[s\] — a derailment;
//! * wheel lift: a wheel's vertical force at or below zero — a derailment (only for wheel/rail
//!   elements with an axle load, whose normal forces are known);
//! * divergence: a non-finite state, a force law that fails (a wheelset beyond its geometry table),
//!   or a wheelset's lateral displacement beyond `divergence_limit`.
//!
//! A derailment (when `stop_on_derailment`) or a divergence stops the run: the result keeps every
//! sample up to the last finite state and names the event that stopped it; no kept value is NaN.
//! A cancelled run (the [`CancelToken`]) keeps its samples too and says so.
//!
//! **Batches** ([`simulate_batch`]) run many (model, spec) pairs on scoped threads; each run is
//! the same deterministic computation as alone, so the results equal serial ones bit for bit.
//!
//! Before anything is integrated, [`check`] refuses bad input: a non-positive speed anywhere in
//! the profile, a step above the explicit method's stability limit (estimated from the eigenvalues
//! of linearisations of the model at the profile's lowest and highest speeds: centred, friction
//! joints stuck, and every geometry-table segment including the flange root; [`step_limit`]), a
//! track record too short for the run, non-finite numbers.

use crate::analysis::linear::{wheel_rail_linear_params, Linearization};
use crate::analysis::modal::ModalWork;
use crate::analysis::simulate::ModelSystem;
use crate::cancel::CancelToken;
use crate::elements::scalar::ScalarLaw;
use crate::elements::wheel_rail::{wheel_rail_gains, WheelRailParams, WheelsetForces};
use crate::error::{CoreError, Result};
use crate::integrate::{
    rk4_stable_step_from, sie_stable_step, AdaptiveSettings, DormandPrince, FixedStep, Integrator,
    Method, Observer, RunStats, Sample,
};
use crate::model::compile::{CompiledModel, Resolved, Sparse};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};

fn bad(name: &'static str, value: f64, reason: &'static str) -> CoreError {
    CoreError::InvalidInput {
        name,
        value,
        reason,
    }
}

fn arg(msg: String) -> CoreError {
    CoreError::InvalidArgument(msg)
}

/// Forward speed as a function of time.
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedProfile {
    /// A constant speed \[m/s\].
    Constant(f64),
    /// `from` \[m/s\] until `start` \[s\], linear to `to` \[m/s\] at `end` \[s\], `to` after.
    Ramp {
        /// Initial speed \[m/s\].
        from: f64,
        /// Final speed \[m/s\].
        to: f64,
        /// Start of the ramp \[s\].
        start: f64,
        /// End of the ramp \[s\].
        end: f64,
    },
    /// `speeds[i]` \[m/s\] from `times[i]` \[s\] (`times[0]` = 0, increasing) to the next time.
    Steps {
        /// Start time of each speed \[s\].
        times: Vec<f64>,
        /// The speeds \[m/s\].
        speeds: Vec<f64>,
    },
}

impl SpeedProfile {
    /// Check the profile: finite, speeds > 0, a ramp's end after its start, step times starting
    /// at 0 and increasing.
    pub fn validate(&self) -> Result<()> {
        let speed = |v: f64| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad("speed", v, "must be finite and > 0 [m/s]"))
            }
        };
        match self {
            SpeedProfile::Constant(v) => speed(*v),
            SpeedProfile::Ramp {
                from,
                to,
                start,
                end,
            } => {
                speed(*from)?;
                speed(*to)?;
                if !(start.is_finite() && *start >= 0.0) {
                    return Err(bad("ramp start", *start, "must be finite and >= 0 [s]"));
                }
                if !(end.is_finite() && end > start) {
                    return Err(bad(
                        "ramp end",
                        *end,
                        "must be finite and after the start [s]",
                    ));
                }
                Ok(())
            }
            SpeedProfile::Steps { times, speeds } => {
                if times.is_empty() || times.len() != speeds.len() {
                    return Err(arg(format!(
                        "speed steps: {} times and {} speeds; give one start time per speed, at least one",
                        times.len(),
                        speeds.len()
                    )));
                }
                if times[0] != 0.0 {
                    return Err(bad("step times[0]", times[0], "must be 0 [s]"));
                }
                for w in times.windows(2) {
                    if !(w[1].is_finite() && w[1] > w[0]) {
                        return Err(bad("step time", w[1], "must be finite and increasing [s]"));
                    }
                }
                speeds.iter().try_for_each(|v| speed(*v))
            }
        }
    }

    /// Speed at time `t` \[m/s\].
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        match self {
            SpeedProfile::Constant(v) => *v,
            SpeedProfile::Ramp {
                from,
                to,
                start,
                end,
            } => {
                if t <= *start {
                    *from
                } else if t >= *end {
                    *to
                } else {
                    from + (to - from) * (t - start) / (end - start)
                }
            }
            SpeedProfile::Steps { times, speeds } => {
                let i = times.partition_point(|&s| s <= t).max(1) - 1;
                speeds[i]
            }
        }
    }

    /// Distance travelled from t = 0 to `t` \[m\] (exact integral of the profile).
    #[inline]
    pub fn distance(&self, t: f64) -> f64 {
        match self {
            SpeedProfile::Constant(v) => v * t,
            SpeedProfile::Ramp {
                from,
                to,
                start,
                end,
            } => {
                if t <= *start {
                    from * t
                } else {
                    let tr = t.min(*end) - start;
                    let a = (to - from) / (end - start);
                    let mut d = from * start + from * tr + 0.5 * a * tr * tr;
                    if t > *end {
                        d += to * (t - end);
                    }
                    d
                }
            }
            SpeedProfile::Steps { times, speeds } => {
                let mut d = 0.0;
                for i in 0..times.len() {
                    let t0 = times[i];
                    if t <= t0 {
                        break;
                    }
                    let t1 = times.get(i + 1).copied().unwrap_or(f64::INFINITY).min(t);
                    d += speeds[i] * (t1 - t0);
                }
                d
            }
        }
    }

    /// Lowest and highest speed over \[0, `duration`\] \[m/s\].
    pub fn range(&self, duration: f64) -> (f64, f64) {
        match self {
            SpeedProfile::Constant(v) => (*v, *v),
            SpeedProfile::Ramp { from, to, .. } => (from.min(*to), from.max(*to)),
            SpeedProfile::Steps { times, speeds } => speeds
                .iter()
                .zip(times)
                .filter(|(_, &t)| t <= duration)
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), (&v, _)| {
                    (lo.min(v), hi.max(v))
                }),
        }
    }
}

/// A prescribed force P along a coordinate over a time window: zero before `start`, rising
/// linearly to P over `rise`, held until `release`, zero after (released at once) \[s\]. It adds
/// +Jᵀ·P to the generalised forces (a torque between truck and car body: the coordinate truck
/// yaw − body yaw).
#[derive(Debug, Clone, PartialEq)]
pub struct Forcer {
    /// The coordinate, resolved to DOF indices.
    pub coordinate: Sparse,
    /// Held force P \[N\] or moment \[N·m\].
    pub force: f64,
    /// Start of the rise \[s\].
    pub start: f64,
    /// Rise time \[s\] (0: a step).
    pub rise: f64,
    /// Release time \[s\].
    pub release: f64,
}

impl Forcer {
    /// The force at time `t` \[N\] or \[N·m\].
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        if t < self.start || t >= self.release {
            0.0
        } else if self.rise > 0.0 && t < self.start + self.rise {
            self.force * (t - self.start) / self.rise
        } else {
            self.force
        }
    }
}

/// The report's suspension dither: every friction break-out F becomes F·(1 + a·sin(2πft)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dither {
    /// Relative amplitude a \[-\], 0 ≤ a < 1.
    pub amplitude: f64,
    /// Frequency f \[Hz\].
    pub frequency: f64,
}

/// Track irregularities on a uniform distance grid starting at distance 0.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackSamples {
    step: f64,
    len: usize,
    /// Alignment, cross-level, gauge widening \[m\]; an empty channel is zero.
    channels: [Vec<f64>; 3],
}

impl TrackSamples {
    /// Samples every `step` \[m\] from distance 0 of alignment, cross-level and gauge widening
    /// \[m\] (empty slices for absent channels; the others of equal length ≥ 2).
    pub fn new(
        step: f64,
        alignment: Vec<f64>,
        cross_level: Vec<f64>,
        gauge: Vec<f64>,
    ) -> Result<Self> {
        if !(step.is_finite() && step > 0.0) {
            return Err(bad("track step", step, "must be finite and > 0 [m]"));
        }
        let channels = [alignment, cross_level, gauge];
        let len = channels.iter().map(Vec::len).max().unwrap_or(0);
        if len < 2 {
            return Err(arg(
                "track: at least one channel with 2 or more samples is needed".into(),
            ));
        }
        for (name, c) in ["alignment", "cross_level", "gauge"].iter().zip(&channels) {
            if !c.is_empty() && c.len() != len {
                return Err(arg(format!(
                    "track: channel {name} has {} samples, another has {len}; give equal lengths",
                    c.len()
                )));
            }
            if let Some((i, v)) = c.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(arg(format!(
                    "track: {name}[{i}] = {v} m is not finite (a gap in the record?)"
                )));
            }
        }
        Ok(Self {
            step,
            len,
            channels,
        })
    }

    /// Length covered \[m\].
    pub fn length(&self) -> f64 {
        (self.len - 1) as f64 * self.step
    }

    /// The sampling step \[m\].
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Values (alignment, cross-level, gauge) \[m\] at distance `x` \[m\] by linear interpolation
    /// (held at the ends) and the alignment's slope dy_a/dx \[-\].
    #[inline]
    pub fn at(&self, x: f64) -> ([f64; 3], f64) {
        let u = (x / self.step).clamp(0.0, (self.len - 1) as f64);
        let i = (u as usize).min(self.len - 2);
        let f = u - i as f64;
        let mut out = [0.0; 3];
        for (o, c) in out.iter_mut().zip(&self.channels) {
            if !c.is_empty() {
                *o = c[i] + f * (c[i + 1] - c[i]);
            }
        }
        let a = &self.channels[0];
        let slope = if a.is_empty() || !(0.0..=self.length()).contains(&x) {
            0.0
        } else {
            (a[i + 1] - a[i]) / self.step
        };
        (out, slope)
    }
}

/// An initial disturbance of one DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disturbance {
    /// DOF index.
    pub dof: usize,
    /// Added displacement \[m\] or \[rad\].
    pub displacement: f64,
    /// Added velocity \[m/s\] or \[rad/s\].
    pub velocity: f64,
}

/// Derailment and divergence checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventSettings {
    /// How long Nadal's limit must be exceeded to count as a derailment \[s\] (default 0.05 s).
    pub nadal_time: f64,
    /// Friction coefficient of Nadal's formula \[-\] (default 0.5).
    pub nadal_friction: f64,
    /// Flange angle δ of Nadal's formula \[rad\]; default the largest contact angle of the
    /// geometry tables, else 75° (an AAR-1B-type flange).
    pub flange_angle: Option<f64>,
    /// Stop the run at a derailment event (Nadal, wheel lift) (default true).
    pub stop_on_derailment: bool,
    /// Largest |lateral displacement| of a wheelset relative to the track before the run counts
    /// as diverged \[m\] (default none; a geometry table's end always stops it).
    pub divergence_limit: Option<f64>,
}

impl Default for EventSettings {
    fn default() -> Self {
        Self {
            nadal_time: 0.05,
            nadal_friction: 0.5,
            flange_angle: None,
            stop_on_derailment: true,
            divergence_limit: None,
        }
    }
}

/// Default flange angle of Nadal's limit without a geometry table \[rad\] (75°).
pub const DEFAULT_FLANGE_ANGLE: f64 = 75.0 * PI / 180.0;

/// The integration method of a run: one of the fixed-step methods of [`crate::integrate`], or
/// the error-controlled Dormand–Prince 5(4) pair ([`DormandPrince`]) with its located events,
/// recorded on the grid of `step`·`decimation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RunMethod {
    /// Classical RK4 (switches seen at step ends).
    Rk4,
    /// RK4 with located events.
    Rk4Events,
    /// Semi-implicit Euler with located events (one right-hand side per step).
    SemiImplicitEuler,
    /// Adaptive Dormand–Prince 5(4) with located events (tolerances [`RunSpec::rtol`],
    /// [`RunSpec::atol`]).
    DormandPrince,
}

impl RunMethod {
    /// Stable name: `rk4`, `rk4-events`, `semi-implicit-euler`, `dopri5`.
    pub const fn name(self) -> &'static str {
        match self {
            RunMethod::Rk4 => "rk4",
            RunMethod::Rk4Events => "rk4-events",
            RunMethod::SemiImplicitEuler => "semi-implicit-euler",
            RunMethod::DormandPrince => "dopri5",
        }
    }

    /// Parse a [`RunMethod::name`].
    pub fn from_name(name: &str) -> Option<RunMethod> {
        match name {
            "dopri5" => Some(RunMethod::DormandPrince),
            other => Method::from_name(other).map(RunMethod::from),
        }
    }

    /// The fixed-step method, or `None` for the adaptive one.
    pub const fn fixed(self) -> Option<Method> {
        match self {
            RunMethod::Rk4 => Some(Method::Rk4),
            RunMethod::Rk4Events => Some(Method::Rk4Events),
            RunMethod::SemiImplicitEuler => Some(Method::SemiImplicitEuler),
            RunMethod::DormandPrince => None,
        }
    }
}

impl From<Method> for RunMethod {
    fn from(m: Method) -> Self {
        match m {
            Method::Rk4 => RunMethod::Rk4,
            Method::Rk4Events => RunMethod::Rk4Events,
            Method::SemiImplicitEuler => RunMethod::SemiImplicitEuler,
        }
    }
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Forward speed vs time.
    pub speed: SpeedProfile,
    /// Duration \[s\].
    pub duration: f64,
    /// Fixed step \[s\]; for [`RunMethod::DormandPrince`] the base of the recording grid
    /// (samples every `step`·`decimation`) and the largest step.
    pub step: f64,
    /// Integration method.
    pub method: RunMethod,
    /// Relative tolerance of [`RunMethod::DormandPrince`] \[-\] (default 1e-6).
    pub rtol: f64,
    /// Absolute tolerance of [`RunMethod::DormandPrince`], in state units (\[m\], \[rad\],
    /// \[m/s\], \[rad/s\]; default 1e-9).
    pub atol: f64,
    /// Record every `decimation`-th step (≥ 1).
    pub decimation: usize,
    /// Initial state \[q, q̇\] (2n values) or empty for rest in the centred position.
    pub initial_state: Vec<f64>,
    /// Disturbances added to the initial state.
    pub disturbances: Vec<Disturbance>,
    /// Prescribed forces over time windows.
    pub forcers: Vec<Forcer>,
    /// Dither of the friction break-outs.
    pub dither: Option<Dither>,
    /// Track irregularities.
    pub track: Option<TrackSamples>,
    /// Track distance of the leading wheelset at t = 0 \[m\]; default the largest wheelset offset
    /// (the last wheelset starts at the record's first sample).
    pub track_start: Option<f64>,
    /// Derailment and divergence checks.
    pub events: EventSettings,
    /// Refuse a step above the estimated stability limit of the method (default true).
    pub check_stability: bool,
}

impl RunSpec {
    /// A run at constant `speed` \[m/s\] for `duration` \[s\] with step `step` \[s\] (RK4 with
    /// event location, every step recorded, at rest, no inputs).
    pub fn new(speed: f64, duration: f64, step: f64) -> Self {
        Self {
            speed: SpeedProfile::Constant(speed),
            duration,
            step,
            method: RunMethod::Rk4Events,
            rtol: 1e-6,
            atol: 1e-9,
            decimation: 1,
            initial_state: Vec::new(),
            disturbances: Vec::new(),
            forcers: Vec::new(),
            dither: None,
            track: None,
            track_start: None,
            events: EventSettings::default(),
            check_stability: true,
        }
    }

    /// Number of steps of the run.
    pub fn steps(&self) -> usize {
        (self.duration / self.step).round() as usize
    }
}

/// Kinds of event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Nadal's limit exceeded for the stated time (a derailment).
    Nadal,
    /// A wheel's vertical force at or below zero (a derailment).
    WheelLift,
    /// Non-finite state, a failing force law or a wheelset beyond the divergence limit.
    Divergence,
}

impl EventKind {
    /// Stable name: `nadal`, `wheel_lift`, `divergence`.
    pub const fn name(self) -> &'static str {
        match self {
            EventKind::Nadal => "nadal",
            EventKind::WheelLift => "wheel_lift",
            EventKind::Divergence => "divergence",
        }
    }
}

/// An event of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEvent {
    /// What happened.
    pub kind: EventKind,
    /// When \[s\].
    pub time: f64,
    /// Wheel/rail element (wheelset) index, if one.
    pub wheelset: Option<usize>,
    /// Wheel: 0 right, 1 left, if one.
    pub wheel: Option<usize>,
    /// The quantity that triggered it (L/V \[-\], vertical force \[N\], displacement \[m\]).
    pub value: f64,
    /// A sentence saying what happened.
    pub message: String,
}

/// Per-wheel output channels (name, unit), in the order of [`RunResult::wheels`].
pub const WHEEL_CHANNELS: [(&str, &str); 10] = [
    ("normal_force", "N"),
    ("lateral_force", "N"),
    ("vertical_force", "N"),
    ("l_over_v", "-"),
    ("unloading", "-"),
    ("longitudinal_creepage", "-"),
    ("lateral_creepage", "-"),
    ("spin_creepage", "1/m"),
    ("contact_angle", "rad"),
    ("flange_contact", "-"),
];

/// The results of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// Number of DOFs n.
    pub dofs: usize,
    /// Number of elements.
    pub elements: usize,
    /// Number of wheel/rail elements (each with two wheels).
    pub wheelsets: usize,
    /// Whether every wheel/rail element has an axle load (so its normal force, vertical force,
    /// L/V and unloading channels are meaningful; they are 0 otherwise).
    pub has_loads: bool,
    /// Sample times \[s\].
    pub time: Vec<f64>,
    /// States \[q, q̇\] per sample, sample-major (rows × 2n).
    pub state: Vec<f64>,
    /// Forward speed per sample \[m/s\].
    pub speed: Vec<f64>,
    /// Travelled distance per sample \[m\].
    pub distance: Vec<f64>,
    /// Element forces per sample (rows × elements; see [`ModelSystem::outputs`]).
    pub element_forces: Vec<f64>,
    /// Wheel channels per sample: rows × wheelsets × 2 (right, left) × [`WHEEL_CHANNELS`].
    pub wheels: Vec<f64>,
    /// Each wheel/rail element's lateral coordinate y (its wheelset's lateral displacement) per
    /// sample, rows × wheelsets \[m\].
    pub wheelset_lateral: Vec<f64>,
    /// Every event, in time order.
    pub events: Vec<RunEvent>,
    /// The event that stopped the run, if one did.
    pub stopped_by: Option<RunEvent>,
    /// Whether the run was cancelled before its end.
    pub cancelled: bool,
    /// The method.
    pub method: RunMethod,
    /// The step \[s\] (for [`RunMethod::DormandPrince`]: the recording grid's base step).
    pub step: f64,
    /// The estimated stability limit of the method \[s\], if computed.
    pub stable_step: Option<f64>,
    /// Integration counts.
    pub stats: RunStats,
}

impl RunResult {
    /// Number of recorded samples.
    pub fn rows(&self) -> usize {
        self.time.len()
    }
}

/// The stability limit of a fixed-step method and the linearised state that sets it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepLimit {
    /// The estimated largest stable step \[s\].
    pub step: f64,
    /// The linearisation whose eigenvalue sets it, in words (e.g. "flange contact of
    /// front_truck.leading_contact, ... (table segment y = 12.25 to 12.50 mm), friction joints
    /// stuck").
    pub state: String,
}

/// The smallest stable step of `method` over the eigenvalues of the row-major m×m state matrix
/// `a` at `speed` \[m/s\] (`None`: no eigenvalue limits it), from the modal analysis' balanced
/// real Schur solver without eigenvectors ([`ModalWork::eigenvalues`]), skipping the eigenvalues
/// that cannot give a step below `bound` \[s\]: for Re λ ≤ 0 the first exit of h·λ from RK4's
/// region is at |hλ| ≥ 2.6155 (the smallest boundary radius over the left half plane, off the
/// real axis; 2.785 on it, 2√2 on the imaginary axis) and semi-implicit Euler's limit is
/// h·|λ| ≥ 2(√2 − 1) = 0.828 (at real λ), so an eigenvalue with bound·|λ| below 2.6 (0.82) is
/// passed over.
fn eigen_step_limit(
    work: &mut ModalWork,
    a: &[f64],
    m: usize,
    method: Method,
    bound: f64,
    speed: f64,
) -> Result<Option<f64>> {
    let reach = match method {
        Method::Rk4 | Method::Rk4Events => 2.6,
        Method::SemiImplicitEuler => 0.82,
    };
    let mut limit = f64::INFINITY;
    for z in work.eigenvalues(a, m, speed)? {
        if reach / z.norm() >= limit.min(bound) {
            continue;
        }
        let h = match method {
            Method::Rk4 | Method::Rk4Events => rk4_stable_step_from(z.re, z.im, 2600),
            Method::SemiImplicitEuler => sie_stable_step(1.0, (-2.0 * z.re).max(0.0), z.norm_sqr()),
        };
        limit = limit.min(h);
    }
    Ok(limit.is_finite().then_some(limit))
}

/// Slope of column `f` over segment `j` (rows j, j + 1) of the grid `y` \[unit of f per m\].
fn segment_slope(y: &[f64], f: &[f64], j: usize) -> f64 {
    (f[j + 1] - f[j]) / (y[j + 1] - y[j])
}

/// Whether a table row `j` is a flange contact: a contact angle above
/// [`crate::elements::wheel_rail::law::FLANGE_ANGLE`] on either wheel (per-wheel columns, or ±½
/// of the contact-angle difference).
fn flange_row(g: &crate::model::ConstraintFunctions, j: usize) -> bool {
    use crate::elements::wheel_rail::law::FLANGE_ANGLE;
    match (&g.right, &g.left) {
        (Some(r), Some(l)) => {
            r.contact_angle[j] > FLANGE_ANGLE || l.contact_angle[j] > FLANGE_ANGLE
        }
        _ => 0.5 * g.contact_angle_difference[j].abs() > FLANGE_ANGLE,
    }
}

/// A wheel/rail element's geometry numbers in one contact state of the step check: `None` keeps
/// the centred linearisation's.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ContactGains {
    /// Index of the element in the model.
    element: usize,
    /// Conicity ½·dΔr/dy \[-\].
    conicity: Option<f64>,
    /// Gravitational stiffness −dQ_y/dy (plus the flange spring's stiffness) \[N/m\].
    gravitational_stiffness: f64,
    /// Slope of the contact-angle difference \[rad/m\].
    contact_angle_slope: Option<f64>,
    /// Slope of the roll constraint \[rad/m\].
    roll_slope: Option<f64>,
}

/// What the step check linearises (see [`step_limit`]): the centred linearisation with the rigid
/// sliders free, the Jenkins joints' stuck gains (overrides), and the wheel/rail contact states,
/// each with its description.
struct StepPlan {
    free: Linearization,
    stuck: BTreeMap<String, f64>,
    contact: Vec<(String, Vec<ContactGains>)>,
}

/// The plan of the step check for `model`: for each group of wheel/rail elements sharing a table
/// grid, every segment of the table (each element of the group at its own table's slopes there,
/// a dead-band flange spring's stiffness added where the segment lies beyond its clearance;
/// segments with the slopes of an earlier one left out), and the elements with a flange spring and
/// no table in flange contact.
fn step_plan(model: &CompiledModel) -> StepPlan {
    let mut free = Linearization::default();
    let mut stuck = BTreeMap::new();
    for (name, e) in model.element_names.iter().zip(&model.elements) {
        if let Resolved::Scalar { law, .. } = e {
            match law {
                // Rigid sliders free: their equivalent damping zero (stuck, they are a constraint
                // the simulator solves exactly).
                ScalarLaw::Coulomb(_) => {
                    free.overrides.insert(format!("{name}.damping"), 0.0);
                }
                // Jenkins joints stuck: their stick stiffness k_s (0 without a break-out), no
                // damping — the gains at rest.
                ScalarLaw::Jenkins(..) => {
                    let (k, c) = law.linear_gains().unwrap_or((0.0, 0.0));
                    stuck.insert(format!("{name}.stiffness"), k);
                    stuck.insert(format!("{name}.damping"), c);
                }
                _ => {}
            }
        }
    }
    let mut contact: Vec<(String, Vec<ContactGains>)> = Vec::new();
    let mut grids: Vec<(&[f64], Vec<usize>)> = Vec::new();
    let mut springs_only: Vec<usize> = Vec::new();
    for (i, e) in model.elements.iter().enumerate() {
        if let Resolved::WheelRail { element, .. } = e {
            match &element.geometry {
                Some(g) => {
                    let y = g.y.as_slice();
                    match grids.iter_mut().find(|(gy, _)| {
                        gy.len() == y.len()
                            && gy.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits())
                    }) {
                        Some((_, members)) => members.push(i),
                        None => grids.push((y, vec![i])),
                    }
                }
                None if element.flange.is_some() => springs_only.push(i),
                None => {}
            }
        }
    }
    for (y, members) in &grids {
        let names: Vec<&str> = members
            .iter()
            .map(|&i| model.element_names[i].as_str())
            .collect();
        for j in 0..y.len() - 1 {
            let mut gains = Vec::with_capacity(members.len());
            let mut flange = false;
            for &i in members {
                let Resolved::WheelRail { element, .. } = &model.elements[i] else {
                    continue;
                };
                let Some(g) = element.geometry.as_deref() else {
                    continue;
                };
                let mut kg = -segment_slope(y, &g.lateral_force, j);
                if let Some(f) = &element.flange {
                    if y[j].abs().max(y[j + 1].abs()) > f.clearance {
                        kg += f.stiffness;
                        flange = true;
                    }
                }
                flange |= flange_row(g, j) || flange_row(g, j + 1);
                gains.push(ContactGains {
                    element: i,
                    conicity: Some(0.5 * segment_slope(y, &g.delta_r, j)),
                    gravitational_stiffness: kg,
                    contact_angle_slope: Some(segment_slope(y, &g.contact_angle_difference, j)),
                    roll_slope: Some(segment_slope(y, &g.roll, j)),
                });
            }
            // A segment with the slopes of an earlier one (a linear stretch of the table) gives
            // the same eigenvalues.
            if contact.iter().any(|(_, o)| *o == gains) {
                continue;
            }
            let what = if flange { "flange contact" } else { "contact" };
            contact.push((
                format!(
                    "{what} of {} (geometry table segment y = {:.2} to {:.2} mm)",
                    names.join(", "),
                    1e3 * y[j],
                    1e3 * y[j + 1]
                ),
                gains,
            ));
        }
    }
    if !springs_only.is_empty() {
        let mut gains = Vec::new();
        let mut names = Vec::new();
        for &i in &springs_only {
            if let Resolved::WheelRail { element, .. } = &model.elements[i] {
                let k = element.flange.map_or(0.0, |f| f.stiffness);
                gains.push(ContactGains {
                    element: i,
                    conicity: None,
                    gravitational_stiffness: element.params.gravitational_stiffness + k,
                    contact_angle_slope: None,
                    roll_slope: None,
                });
                names.push(model.element_names[i].as_str());
            }
        }
        contact.push((
            format!("flange-spring contact of {}", names.join(", ")),
            gains,
        ));
    }
    StepPlan {
        free,
        stuck,
        contact,
    }
}

/// The state matrix of `lin`'s linearisation at `speed` \[m/s\] with the wheel/rail elements of
/// `gains` at those geometry numbers instead of their centred ones (`centred`: each element's
/// parameters under `lin`, by element index): A₀ with −M⁻¹·ΔK and −M⁻¹·ΔC(V) added to its lower
/// blocks, ΔK and ΔC the differences of [`wheel_rail_gains`] on the element's rows — the same
/// matrix as the linearisation with these numbers as overrides (tested).
fn contact_state_matrix(
    model: &CompiledModel,
    a0: &[f64],
    minv: &[f64],
    centred: &[Option<WheelRailParams>],
    gains: &[ContactGains],
    speed: f64,
) -> Vec<f64> {
    let n = model.n();
    let mut dk = vec![0.0; n * n];
    let mut dc = vec![0.0; n * n];
    for g in gains {
        let (
            Resolved::WheelRail {
                lateral,
                yaw,
                torsion,
                ..
            },
            Some(p0),
        ) = (&model.elements[g.element], centred[g.element])
        else {
            continue;
        };
        let p = WheelRailParams {
            conicity: g.conicity.unwrap_or(p0.conicity),
            gravitational_stiffness: g.gravitational_stiffness,
            contact_angle_slope: g.contact_angle_slope.unwrap_or(p0.contact_angle_slope),
            roll_slope: g.roll_slope.unwrap_or(p0.roll_slope),
            ..p0
        };
        let (k1, c1) = wheel_rail_gains(&p, speed);
        let (k0, c0) = wheel_rail_gains(&p0, speed);
        let rows: [Option<&Sparse>; 3] = [Some(lateral), Some(yaw), torsion.as_ref()];
        for (a, ra) in rows.iter().enumerate() {
            let Some(ra) = ra else { continue };
            for (b, rb) in rows.iter().enumerate() {
                let Some(rb) = rb else { continue };
                let (gk, gc) = (k1[a][b] - k0[a][b], c1[a][b] - c0[a][b]);
                for &(i, ci) in ra.iter() {
                    for &(j, cj) in rb.iter() {
                        dk[i * n + j] += gk * ci * cj;
                        dc[i * n + j] += gc * ci * cj;
                    }
                }
            }
        }
    }
    let s = 2 * n;
    let mut a = a0.to_vec();
    for r in 0..n {
        for c in 0..n {
            let (mut sk, mut sc) = (0.0, 0.0);
            for k in 0..n {
                sk += minv[r * n + k] * dk[k * n + c];
                sc += minv[r * n + k] * dc[k * n + c];
            }
            a[(n + r) * s + c] -= sk;
            a[(n + r) * s + n + c] -= sc;
        }
    }
    a
}

/// The estimated largest stable step of `method` \[s\] for `model` at speed `speed` \[m/s\] and
/// the state that sets it: the smallest over the eigenvalues λ of several linearisations of
/// RK4's limit |R(hλ)| ≤ 1 ([`crate::integrate::rk4_stable_step`]) or the semi-implicit Euler limit of the
/// equivalent oscillator ω² = |λ|², c/m = −2 Re λ ([`sie_stable_step`]). The linearisations:
///
/// * the centred one (the default [`Linearization`]: nonlinear elements at their describing
///   functions), rigid sliders free (their equivalent damping zero);
/// * the same with every Jenkins joint stuck (its stick stiffness k_s, no damping);
/// * for every segment of each wheel/rail element's geometry table, the element's gains at that
///   segment's local slopes (conicity ½·dΔr/dy, gravitational stiffness −dQ_y/dy plus a dead-band
///   flange spring beyond its clearance, contact-angle slope, roll slope), every element sharing
///   the table grid at the same segment, joints at their describing functions and stuck. The
///   flange root of a table is where these slopes jump (a contact-angle and lateral-force jump
///   over one row): a very stiff lateral spring and, through the roll slope, a large lateral creep
///   damping while a wheelset is in flange contact, which the centred linearisation never sees;
/// * wheel/rail elements without tables but with a flange spring: its stiffness added.
///
/// Eigenvalues with Re λ > 0 (a growing mode of a destabilising segment) limit nothing.
/// `None` when no eigenvalue limits the step.
pub fn step_limit(model: &CompiledModel, speed: f64, method: Method) -> Result<Option<StepLimit>> {
    let plan = step_plan(model);
    let n = model.n();
    let minv = nalgebra::DMatrix::from_row_slice(n, n, &model.mass)
        .try_inverse()
        .ok_or_else(|| CoreError::InvalidModel("the mass matrix is singular".into()))?;
    let minv: Vec<f64> = (0..n * n).map(|k| minv[(k / n, k % n)]).collect();
    let mut variants = vec![(
        "friction joints at their describing functions",
        plan.free.clone(),
    )];
    if !plan.stuck.is_empty() {
        let mut lin = plan.free.clone();
        lin.overrides
            .extend(plan.stuck.iter().map(|(k, v)| (k.clone(), *v)));
        variants.push(("friction joints stuck", lin));
    }
    let mut best: Option<StepLimit> = None;
    let mut work = ModalWork::new(2 * n);
    for (joints, lin) in &variants {
        let a0 = model.linearise(lin)?.state_matrix(speed)?;
        let centred: Vec<Option<WheelRailParams>> = model
            .element_names
            .iter()
            .zip(&model.elements)
            .map(|(name, e)| match e {
                Resolved::WheelRail { element, .. } => {
                    wheel_rail_linear_params(name, element, lin).map(Some)
                }
                Resolved::Scalar { .. } => Ok(None),
            })
            .collect::<Result<_>>()?;
        let mut consider = |what: &str, a: &[f64]| -> Result<()> {
            let bound = best.as_ref().map_or(f64::INFINITY, |b| b.step);
            if let Some(h) = eigen_step_limit(&mut work, a, 2 * n, method, bound, speed)? {
                if h < bound {
                    best = Some(StepLimit {
                        step: h,
                        state: format!("{what}, {joints}"),
                    });
                }
            }
            Ok(())
        };
        consider("the centred linearisation", &a0)?;
        for (what, gains) in &plan.contact {
            let a = contact_state_matrix(model, &a0, &minv, &centred, gains, speed);
            consider(what, &a)?;
        }
    }
    Ok(best)
}

/// The estimated largest stable step of `method` \[s\] for `model` at speed `speed` \[m/s\]: the
/// step of [`step_limit`] (the smallest over the centred linearisation, the friction joints
/// stuck and every geometry-table segment, flange contact included). `None` when no eigenvalue
/// limits it.
pub fn stable_step(model: &CompiledModel, speed: f64, method: Method) -> Result<Option<f64>> {
    Ok(step_limit(model, speed, method)?.map(|l| l.step))
}

/// What [`check`] found: the resolved settings of a valid run.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    /// Steps to integrate.
    pub steps: usize,
    /// Initial state \[q, q̇\].
    pub initial: Vec<f64>,
    /// Estimated stability limit \[s\] (when checked).
    pub stable_step: Option<f64>,
    /// Track distance of the leading wheelset at t = 0 \[m\].
    pub track_start: f64,
    /// Flange angle of Nadal's limit \[rad\].
    pub flange_angle: f64,
}

fn largest_table_angle(model: &CompiledModel) -> Option<f64> {
    let mut best: Option<f64> = None;
    for e in &model.elements {
        if let Resolved::WheelRail { element, .. } = e {
            if let Some(g) = &element.geometry {
                for side in [&g.right, &g.left].into_iter().flatten() {
                    for a in &side.contact_angle {
                        best = Some(best.map_or(a.abs(), |b: f64| b.max(a.abs())));
                    }
                }
            }
        }
    }
    best
}

/// Check `spec` for `model` before any time is spent (see the module documentation).
pub fn check(model: &CompiledModel, spec: &RunSpec) -> Result<Checked> {
    spec.speed.validate()?;
    let n = model.n();
    if !(spec.duration.is_finite() && spec.duration > 0.0) {
        return Err(bad("duration", spec.duration, "must be finite and > 0 [s]"));
    }
    if !(spec.step.is_finite() && spec.step > 0.0 && spec.step <= spec.duration) {
        return Err(bad(
            "step",
            spec.step,
            "must be finite, > 0 and not above the duration [s]",
        ));
    }
    let steps = spec.steps();
    if steps as f64 > 1e10 {
        return Err(bad("duration/step", steps as f64, "more than 1e10 steps"));
    }
    if spec.decimation == 0 {
        return Err(bad("decimation", 0.0, "must be >= 1"));
    }
    let mut initial = if spec.initial_state.is_empty() {
        vec![0.0; 2 * n]
    } else if spec.initial_state.len() == 2 * n {
        spec.initial_state.clone()
    } else {
        return Err(arg(format!(
            "initial_state has {} values; the model has {n} DOFs, so 2n = {} (displacements, then velocities)",
            spec.initial_state.len(),
            2 * n
        )));
    };
    for d in &spec.disturbances {
        if d.dof >= n {
            return Err(arg(format!(
                "disturbance of DOF index {}: the model has {n} DOFs",
                d.dof
            )));
        }
        initial[d.dof] += d.displacement;
        initial[n + d.dof] += d.velocity;
    }
    if let Some(v) = initial.iter().find(|v| !v.is_finite()) {
        return Err(bad("initial state", *v, "must be finite"));
    }
    for f in &spec.forcers {
        if f.coordinate.iter().any(|&(i, _)| i >= n) {
            return Err(arg("a forcer names a DOF index beyond the model".into()));
        }
        for (name, v) in [
            ("forcer force", f.force),
            ("forcer start", f.start),
            ("forcer rise", f.rise),
            ("forcer release", f.release),
        ] {
            if !v.is_finite() {
                return Err(bad(name, v, "must be finite"));
            }
        }
        if f.rise < 0.0 || f.release < f.start + f.rise {
            return Err(bad(
                "forcer release",
                f.release,
                "must come after start + rise, with rise >= 0 [s]",
            ));
        }
    }
    if let Some(d) = spec.dither {
        if !(d.amplitude.is_finite() && (0.0..1.0).contains(&d.amplitude)) {
            return Err(bad(
                "dither amplitude",
                d.amplitude,
                "must be in [0, 1) [-]",
            ));
        }
        if !(d.frequency.is_finite() && d.frequency >= 0.0) {
            return Err(bad(
                "dither frequency",
                d.frequency,
                "must be finite and >= 0 [Hz]",
            ));
        }
    }
    let ev = &spec.events;
    if !(ev.nadal_time.is_finite() && ev.nadal_time >= 0.0) {
        return Err(bad(
            "nadal_time",
            ev.nadal_time,
            "must be finite and >= 0 [s]",
        ));
    }
    if !(ev.nadal_friction.is_finite() && ev.nadal_friction >= 0.0) {
        return Err(bad(
            "nadal_friction",
            ev.nadal_friction,
            "must be finite and >= 0 [-]",
        ));
    }
    let flange_angle = ev
        .flange_angle
        .or_else(|| largest_table_angle(model))
        .unwrap_or(DEFAULT_FLANGE_ANGLE);
    if !(flange_angle > 0.0 && flange_angle < 0.5 * PI) {
        return Err(bad(
            "flange_angle",
            flange_angle,
            "must be in (0, pi/2) [rad]",
        ));
    }
    if let Some(l) = ev.divergence_limit {
        if !(l.is_finite() && l > 0.0) {
            return Err(bad("divergence_limit", l, "must be finite and > 0 [m]"));
        }
    }
    // Wheelset offsets behind the leading one.
    let positions: Vec<f64> = model
        .elements
        .iter()
        .filter_map(|e| match e {
            Resolved::WheelRail { position, .. } => Some(*position),
            _ => None,
        })
        .collect();
    let lead = positions.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let spread = positions.iter().map(|p| lead - p).fold(0.0f64, f64::max);
    let track_start = spec.track_start.unwrap_or(spread);
    if let Some(track) = &spec.track {
        if !track_start.is_finite() || track_start - spread < -1e-9 {
            return Err(bad(
                "track_start",
                track_start,
                "must leave every wheelset on the record: at least the distance from the leading to the last wheelset [m]",
            ));
        }
        let needed = track_start + spec.speed.distance(spec.duration);
        if needed > track.length() * (1.0 + 1e-12) + 1e-9 {
            return Err(arg(format!(
                "track: the record covers {:.6} m but the run needs {:.6} m (leading wheelset from {:.6} m, {:.6} m travelled); give a longer track or a shorter run",
                track.length(),
                needed,
                track_start,
                spec.speed.distance(spec.duration)
            )));
        }
    }
    if spec.method == RunMethod::DormandPrince {
        AdaptiveSettings::new(spec.rtol, spec.atol)?;
    }
    let stable = if let (true, Some(method)) = (spec.check_stability, spec.method.fixed()) {
        let (lo, hi) = spec.speed.range(spec.duration);
        let a = step_limit(model, lo, method)?.map(|l| (l, lo));
        // The same speed gives the same limit: skip the second eigen analysis.
        let b = if hi.to_bits() != lo.to_bits() {
            step_limit(model, hi, method)?.map(|l| (l, hi))
        } else {
            None
        };
        let limit = match (a, b) {
            (Some(x), Some(y)) => Some(if y.0.step < x.0.step { y } else { x }),
            (x, None) => x,
            (None, y) => y,
        };
        if let Some((limit, speed)) = &limit {
            if spec.step > limit.step {
                return Err(arg(format!(
                    "step = {:e} s is above the stability limit {:e} s of {} for this system, set by {} at {speed} m/s; give a step of at most {:.3e} s",
                    spec.step,
                    limit.step,
                    spec.method.name(),
                    limit.state,
                    limit.step
                )));
            }
        }
        limit.map(|(l, _)| l.step)
    } else {
        None
    };
    Ok(Checked {
        steps,
        initial,
        stable_step: stable,
        track_start,
        flange_angle,
    })
}

/// Records samples, computes the outputs and checks the events.
struct Recorder<'a> {
    decimation: usize,
    /// Record every `decimation`-th step by itself (fixed-step methods); the adaptive driver
    /// records its grid points instead.
    auto_record: bool,
    /// Advance `progress` by the completed steps (fixed-step methods).
    step_progress: bool,
    result: RunResult,
    forces: Vec<f64>,
    wheels: Vec<WheelsetForces>,
    /// Whether any wheel has a static load (then the derailment checks read the wheels).
    needs_wheels: bool,
    /// Each wheel's vertical force \[N\] and L/V \[-\] at the checked sample (wheelset-major,
    /// right wheel first).
    loads: Vec<[f64; 2]>,
    /// The recorded row of wheel channels under construction (kept to save its allocation).
    row: Vec<f64>,
    lateral_rows: Vec<&'a Sparse>,
    static_wheel_load: Vec<f64>,
    nadal_limit: f64,
    settings: EventSettings,
    /// Start time of a running Nadal exceedance per wheel (located within its step).
    nadal_since: Vec<Option<f64>>,
    lifted: Vec<bool>,
    /// No wheel lifted and no Nadal exceedance running (as of the last check).
    calm: bool,
    /// Whether wheel k (wheelset k / 2) has a static load, i.e. is checked.
    checked: Vec<bool>,
    /// The previous checked sample: its time, each wheel's vertical force and L/V, each
    /// wheelset's lateral displacement (for locating crossings within the step).
    prev_t: Option<f64>,
    prev_loads: Vec<[f64; 2]>,
    prev_lateral: Vec<f64>,
    started: bool,
    /// The last finite state and its time.
    last_good: Option<(f64, Vec<f64>)>,
    /// A buffer of the state's size that the next sample is copied into.
    spare: Vec<f64>,
    last_recorded: f64,
    steps: usize,
    stop: CancelToken,
    user: &'a CancelToken,
    progress: Option<&'a AtomicUsize>,
    unreported: usize,
}

/// The time within (t0, t1] at which a quantity going linearly from `g0` (on the safe side,
/// g0 > 0) to `g1` (≤ 0) crosses zero; `t1` when no previous value is known.
fn crossing(prev: Option<(f64, f64)>, t1: f64, g1: f64) -> f64 {
    match prev {
        Some((t0, g0)) if g0 > 0.0 && g0.is_finite() && g1.is_finite() && g1 <= 0.0 => {
            let theta = (g0 / (g0 - g1)).clamp(0.0, 1.0);
            t0 + theta * (t1 - t0)
        }
        _ => t1,
    }
}

impl<'a> Recorder<'a> {
    fn finish_stop(&mut self, event: RunEvent) {
        if self.result.stopped_by.is_none() {
            self.result.events.push(event.clone());
            self.result.stopped_by = Some(event);
            self.stop.cancel();
        }
    }

    /// Record a sample; false when its outputs were not finite (nothing kept).
    fn record(&mut self, t: f64, y: &[f64], sys: &ModelSystem<'_>) -> bool {
        sys.outputs(t, y, &mut self.forces, &mut self.wheels);
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        for (w, f) in self.wheels.iter().enumerate() {
            for d in [&f.right, &f.left] {
                let load = self.static_wheel_load[w];
                let known = load > 0.0;
                let unloading = if known {
                    1.0 - d.vertical_force / load
                } else {
                    0.0
                };
                let k = |v: f64| if known { v } else { 0.0 };
                row.extend_from_slice(&[
                    k(d.normal_force),
                    d.lateral_force,
                    k(d.vertical_force),
                    k(d.l_over_v),
                    unloading,
                    d.creepage.longitudinal,
                    d.creepage.lateral,
                    d.creepage.spin,
                    d.contact_angle,
                    if d.flange { 1.0 } else { 0.0 },
                ]);
            }
        }
        if !(self.forces.iter().all(|v| v.is_finite()) && row.iter().all(|v| v.is_finite())) {
            self.row = row;
            return false;
        }
        let r = &mut self.result;
        r.time.push(t);
        r.state.extend_from_slice(y);
        r.speed.push(sys.speed_at(t));
        r.distance.push(sys.distance_at(t));
        r.element_forces.extend_from_slice(&self.forces);
        r.wheels.extend_from_slice(&row);
        self.row = row;
        for lat in &self.lateral_rows {
            r.wheelset_lateral
                .push(lat.iter().map(|&(i, a)| a * y[i]).sum());
        }
        self.last_recorded = t;
        true
    }

    /// Check the derailment and divergence events at the sample (t, y) — every step — and
    /// locate a crossing between the previous sample and this one by linear interpolation of
    /// its indicator (vertical force for wheel lift, Nadal's limit − L/V for the start of an
    /// exceedance, the divergence limit − |y| for divergence). The wheels' vertical forces and
    /// L/V come from the evaluation the integrator has just made at this point (or one
    /// evaluation that the next step then reuses). A wheel far from both thresholds (loaded, L/V
    /// at or below the limit, no lift or exceedance running) only has its values kept.
    fn check_events(&mut self, t: f64, y: &[f64], sys: &ModelSystem<'_>) {
        let nw = self.wheels.len();
        if nw == 0 || (!self.needs_wheels && self.settings.divergence_limit.is_none()) {
            return;
        }
        let limit = self.nadal_limit;
        if self.needs_wheels {
            sys.wheel_loads(t, y, &mut self.loads);
            // Every checked wheel far from both thresholds and nothing running (the common
            // case): each one's values are only kept — by swapping the buffers, since the next
            // check overwrites every entry of `loads`.
            if self.calm && self.settings.divergence_limit.is_none() {
                let quiet = self
                    .loads
                    .iter()
                    .zip(&self.checked)
                    .fold(true, |all, (l, &c)| {
                        let [vertical, lv] = *l;
                        all & (!c
                            | ((vertical > 0.0)
                                & (vertical < f64::INFINITY)
                                & (lv <= limit)
                                & (lv > f64::NEG_INFINITY)))
                    });
                if quiet {
                    std::mem::swap(&mut self.loads, &mut self.prev_loads);
                    self.prev_t = Some(t);
                    return;
                }
            }
        }
        let prev_t = self.prev_t;
        for w in 0..nw {
            if let Some(limit) = self.settings.divergence_limit {
                let yw: f64 = self.lateral_rows[w].iter().map(|&(i, a)| a * y[i]).sum();
                let g1 = limit - yw.abs();
                if g1 < 0.0 {
                    let time = crossing(
                        prev_t.map(|t0| (t0, limit - self.prev_lateral[w].abs())),
                        t,
                        g1,
                    );
                    self.finish_stop(RunEvent {
                        kind: EventKind::Divergence,
                        time,
                        wheelset: Some(w),
                        wheel: None,
                        value: yw,
                        message: format!(
                            "wheelset {w} lateral displacement {yw:.6} m beyond the divergence limit {limit} m at t = {time:.6} s"
                        ),
                    });
                    return;
                }
                self.prev_lateral[w] = yw;
            }
            if self.static_wheel_load[w] <= 0.0 {
                continue;
            }
            for k in 2 * w..2 * w + 2 {
                let [vertical, lv] = self.loads[k];
                let quiet = vertical > 0.0
                    && vertical.is_finite()
                    && lv <= limit
                    && lv.is_finite()
                    && !self.lifted[k]
                    && self.nadal_since[k].is_none();
                if quiet {
                    self.prev_loads[k] = [vertical, lv];
                } else if self.check_wheel(k, t, prev_t, vertical, lv) {
                    return;
                }
            }
        }
        self.prev_t = Some(t);
        self.calm = !self.lifted.contains(&true) && self.nadal_since.iter().all(Option::is_none);
    }

    /// [`Recorder::check_events`] for wheel `k` (wheelset k / 2; right wheel at even k) near or
    /// beyond a threshold: wheel lift and Nadal's limit. True when the run stops here.
    #[inline(never)]
    fn check_wheel(
        &mut self,
        k: usize,
        t: f64,
        prev_t: Option<f64>,
        vertical: f64,
        lv: f64,
    ) -> bool {
        if !(vertical.is_finite() && lv.is_finite()) {
            return false;
        }
        let (w, side) = (k / 2, k % 2);
        let [pv, plv] = self.prev_loads[k];
        self.prev_loads[k] = [vertical, lv];
        let wheel_name = if side == 0 { "right" } else { "left" };
        if vertical <= 0.0 {
            if !self.lifted[k] {
                self.lifted[k] = true;
                let time = crossing(prev_t.map(|t0| (t0, pv)), t, vertical);
                let e = RunEvent {
                    kind: EventKind::WheelLift,
                    time,
                    wheelset: Some(w),
                    wheel: Some(side),
                    value: vertical,
                    message: format!(
                        "wheel lift: wheelset {w} {wheel_name} wheel vertical force {vertical:.6} N at t = {time:.6} s"
                    ),
                };
                if self.settings.stop_on_derailment {
                    self.finish_stop(e);
                    return true;
                }
                self.result.events.push(e);
            }
        } else {
            self.lifted[k] = false;
        }
        let limit = self.nadal_limit;
        if lv > limit {
            let start = crossing(prev_t.map(|t0| (t0, limit - plv)), t, limit - lv);
            let since = *self.nadal_since[k].get_or_insert(start);
            if t - since >= self.settings.nadal_time {
                self.nadal_since[k] = None;
                // The exceedance reached its stated duration within this step.
                let time = (since + self.settings.nadal_time).min(t);
                let e = RunEvent {
                    kind: EventKind::Nadal,
                    time,
                    wheelset: Some(w),
                    wheel: Some(side),
                    value: lv,
                    message: format!(
                        "derailment: wheelset {w} {wheel_name} wheel L/V {lv:.4} above Nadal's limit {limit:.4} for {:.4} s (from t = {since:.6} s) at t = {time:.6} s",
                        time - since
                    ),
                };
                if self.settings.stop_on_derailment {
                    self.finish_stop(e);
                    return true;
                }
                self.result.events.push(e);
            }
        } else {
            self.nadal_since[k] = None;
        }
        false
    }
}

impl Observer<ModelSystem<'_>> for Recorder<'_> {
    fn sample(&mut self, kind: Sample, t: f64, y: &[f64], sys: &ModelSystem<'_>) {
        if self.result.stopped_by.is_some() || kind == Sample::Event {
            return;
        }
        if kind == Sample::Start {
            if self.started {
                return;
            }
            self.started = true;
        }
        if kind == Sample::Step {
            self.steps += 1;
            self.unreported += 1;
            if self.unreported >= 1024 {
                if let (Some(p), true) = (self.progress, self.step_progress) {
                    p.fetch_add(self.unreported, Ordering::Relaxed);
                }
                self.unreported = 0;
                if self.user.is_cancelled() {
                    self.stop.cancel();
                }
            }
        }
        // The state is copied into the spare buffer while it is checked, and becomes the last
        // finite state only if every entry is finite (one pass instead of a check and a copy).
        let finite = match &mut self.last_good {
            Some((lt, ly)) => {
                let mut finite = true;
                for (d, &v) in self.spare.iter_mut().zip(y) {
                    finite &= v.is_finite();
                    *d = v;
                }
                if finite {
                    std::mem::swap(ly, &mut self.spare);
                    *lt = t;
                }
                finite
            }
            None => {
                let finite = y.iter().all(|v| v.is_finite());
                if finite {
                    self.last_good = Some((t, y.to_vec()));
                    self.spare = vec![0.0; y.len()];
                }
                finite
            }
        };
        if !finite {
            let why = sys.take_error().map_or_else(
                || "the state became non-finite".to_string(),
                |e| e.to_string(),
            );
            self.finish_stop(RunEvent {
                kind: EventKind::Divergence,
                time: t,
                wheelset: None,
                wheel: None,
                value: f64::NAN,
                message: format!("divergence at t = {t:.6} s: {why}"),
            });
            return;
        }
        if kind == Sample::Start || (self.auto_record && self.steps.is_multiple_of(self.decimation))
        {
            let _ = self.record(t, y, sys);
        }
        self.check_events(t, y, sys);
    }
}

/// Integrate one run of `model` as `spec` says; `cancel` stops it (the result then keeps its
/// samples and has `cancelled` set); `progress`, if given, is advanced by the completed steps.
///
/// # Errors
/// Bad input from [`check`]; a model the simulator cannot build (a singular mass matrix).
pub fn simulate(
    model: &CompiledModel,
    spec: &RunSpec,
    cancel: &CancelToken,
    progress: Option<&AtomicUsize>,
) -> Result<RunResult> {
    let checked = check(model, spec)?;
    simulate_checked(model, spec, &checked, cancel, progress)
}

fn simulate_checked(
    model: &CompiledModel,
    spec: &RunSpec,
    checked: &Checked,
    cancel: &CancelToken,
    progress: Option<&AtomicUsize>,
) -> Result<RunResult> {
    let n = model.n();
    let mut system = ModelSystem::new(model, spec.speed.speed(0.0), Vec::new())?;
    system.set_speed_profile(Some(spec.speed.clone()));
    system.set_track(spec.track.clone(), checked.track_start);
    system.set_dither(spec.dither.map(|d| (d.amplitude, 2.0 * PI * d.frequency)));
    system.set_forcers(spec.forcers.clone());
    let nw = system.wheelset_count();
    let laws = system.wheel_rail_laws();
    let static_wheel_load: Vec<f64> = laws.iter().map(|l| 0.5 * l.axle_load).collect();
    let has_loads = nw > 0 && static_wheel_load.iter().all(|&w| w > 0.0);
    // The derailment checks read every loaded wheel's vertical force and L/V at every step end:
    // the step-end evaluation of the event functions (rigid sliders) makes them too.
    system.set_event_details(static_wheel_load.iter().any(|&w| w > 0.0));
    let lateral_rows: Vec<&Sparse> = model
        .elements
        .iter()
        .filter_map(|e| match e {
            Resolved::WheelRail { lateral, .. } => Some(lateral),
            _ => None,
        })
        .collect();
    let tan = checked.flange_angle.tan();
    let mu = spec.events.nadal_friction;
    let rows_hint = checked.steps / spec.decimation + 2;
    let m = model.elements.len();
    let fixed = spec.method.fixed();
    let result = RunResult {
        dofs: n,
        elements: m,
        wheelsets: nw,
        has_loads,
        time: Vec::with_capacity(rows_hint),
        state: Vec::with_capacity(rows_hint * 2 * n),
        speed: Vec::with_capacity(rows_hint),
        distance: Vec::with_capacity(rows_hint),
        element_forces: Vec::with_capacity(rows_hint * m),
        wheels: Vec::with_capacity(rows_hint * nw * 2 * WHEEL_CHANNELS.len()),
        wheelset_lateral: Vec::with_capacity(rows_hint * nw),
        events: Vec::new(),
        stopped_by: None,
        cancelled: false,
        method: spec.method,
        step: spec.step,
        stable_step: checked.stable_step,
        stats: RunStats::default(),
    };
    let mut rec = Recorder {
        decimation: spec.decimation,
        auto_record: fixed.is_some(),
        step_progress: fixed.is_some(),
        result,
        forces: vec![0.0; m],
        wheels: vec![WheelsetForces::default(); nw],
        needs_wheels: static_wheel_load.iter().any(|&w| w > 0.0),
        loads: vec![[f64::NAN; 2]; 2 * nw],
        checked: (0..2 * nw)
            .map(|k| static_wheel_load[k / 2] > 0.0)
            .collect(),
        calm: true,
        row: Vec::with_capacity(nw * 2 * WHEEL_CHANNELS.len()),
        lateral_rows,
        static_wheel_load,
        nadal_limit: (tan - mu) / (1.0 + mu * tan),
        settings: spec.events,
        nadal_since: vec![None; 2 * nw],
        lifted: vec![false; 2 * nw],
        prev_t: None,
        prev_loads: vec![[f64::NAN; 2]; 2 * nw],
        prev_lateral: vec![0.0; nw],
        started: false,
        last_good: None,
        spare: Vec::new(),
        last_recorded: f64::NEG_INFINITY,
        steps: 0,
        stop: CancelToken::new(),
        user: cancel,
        progress,
        unreported: 0,
    };
    let mut y = checked.initial.clone();
    let stop = rec.stop.clone();
    let outcome = match fixed {
        Some(method) => {
            let mut settings = FixedStep::new(method, spec.step)?;
            settings.chunk_steps = 256;
            let mut integrator = Integrator::new(settings, &system)?;
            integrator.run(&mut system, 0.0, &mut y, checked.steps, &stop, &mut rec)
        }
        None => run_adaptive(spec, checked, &mut system, &mut y, &stop, &mut rec),
    };
    if let (Some(p), true) = (progress, rec.step_progress) {
        p.fetch_add(rec.unreported, Ordering::Relaxed);
    }
    // Keep the last finite state when it was not a recorded sample.
    if let Some((t, ly)) = rec.last_good.take() {
        if t > rec.last_recorded && (rec.result.stopped_by.is_some() || outcome.is_err()) {
            let _ = rec.record(t, &ly, &system);
        }
    }
    let mut result = rec.result;
    match outcome {
        Ok(stats) => result.stats = stats,
        Err(CoreError::Cancelled { completed }) => {
            result.stats.steps = completed;
            if result.stopped_by.is_none() {
                result.cancelled = true;
            }
        }
        Err(
            e @ (CoreError::NonFinite { .. }
            | CoreError::StepUnderflow { .. }
            | CoreError::EventChatter { .. }
            | CoreError::TooManySteps { .. }),
        ) => {
            if result.stopped_by.is_none() {
                let time = match e {
                    CoreError::NonFinite { time, .. }
                    | CoreError::StepUnderflow { time, .. }
                    | CoreError::EventChatter { time, .. }
                    | CoreError::TooManySteps { time, .. } => time,
                    _ => f64::NAN,
                };
                let e = RunEvent {
                    kind: EventKind::Divergence,
                    time,
                    wheelset: None,
                    wheel: None,
                    value: f64::NAN,
                    message: format!("divergence by t = {time:.6} s: {e}"),
                };
                result.events.push(e.clone());
                result.stopped_by = Some(e);
            }
        }
        Err(e) => return Err(e),
    }
    if result.stats.steps == 0 {
        result.stats.steps = rec.steps;
    }
    Ok(result)
}

/// The adaptive run: Dormand–Prince from one point of the recording grid (every
/// `step`·`decimation`) to the next, each grid point recorded, the step carried over between
/// the pieces and limited to the grid spacing; returns the summed counts.
fn run_adaptive(
    spec: &RunSpec,
    checked: &Checked,
    system: &mut ModelSystem<'_>,
    y: &mut [f64],
    stop: &CancelToken,
    rec: &mut Recorder<'_>,
) -> Result<RunStats> {
    let grid = spec.decimation;
    let mut settings = AdaptiveSettings::new(spec.rtol, spec.atol)?;
    settings.max_step = spec.step * grid as f64;
    settings.chunk_steps = 64;
    let mut dp = DormandPrince::new(settings, system)?;
    let mut stats = RunStats::default();
    let mut done = 0usize;
    let mut t = 0.0;
    while done < checked.steps {
        let next = (done + grid).min(checked.steps);
        // The grid time as the fixed-step methods compute it (the same bits).
        let t_next = next as f64 * spec.step;
        if rec.user.is_cancelled() {
            stop.cancel();
        }
        // The derailment checks at the grid point come before its row: one evaluation for both.
        system.set_details_at(Some(t_next));
        let out = dp.run(system, t, y, t_next, stop, rec)?;
        stats.steps += out.run.steps;
        stats.events += out.run.events;
        stats.location_substeps += out.run.location_substeps;
        if let Some(p) = rec.progress {
            p.fetch_add(next - done, Ordering::Relaxed);
        }
        let _ = rec.record(t_next, y, system);
        dp.set_first_step(dp.next_step());
        done = next;
        t = t_next;
        if stop.is_cancelled() {
            return Err(CoreError::Cancelled {
                completed: stats.steps,
            });
        }
    }
    Ok(stats)
}

/// One run of a batch: a model and what to run.
#[derive(Debug, Clone)]
pub struct BatchJob<'a> {
    /// The model.
    pub model: &'a CompiledModel,
    /// The run.
    pub spec: RunSpec,
}

/// Run every job on up to `threads` threads (0: the available cores). Every job is checked
/// first (the first bad one is the error, before anything runs). Each result is the same as
/// [`simulate`] of that job alone, bit for bit. On cancellation the finished runs are kept,
/// running ones end early with `cancelled` set and jobs not started give
/// [`CoreError::Cancelled`].
pub fn simulate_batch(
    jobs: &[BatchJob<'_>],
    threads: usize,
    cancel: &CancelToken,
    progress: Option<&AtomicUsize>,
) -> Result<Vec<Result<RunResult>>> {
    let mut checked = Vec::with_capacity(jobs.len());
    for (i, j) in jobs.iter().enumerate() {
        checked.push(check(j.model, &j.spec).map_err(|e| match e {
            CoreError::InvalidArgument(m) => CoreError::InvalidArgument(format!("run {i}: {m}")),
            other => other,
        })?);
    }
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let threads = if threads == 0 { cores } else { threads }
        .min(jobs.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<Result<RunResult>>> = (0..jobs.len()).map(|_| None).collect();
    let work = |out: &mut Vec<(usize, Result<RunResult>)>| loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        if i >= jobs.len() {
            break;
        }
        let r = if cancel.is_cancelled() {
            Err(CoreError::Cancelled { completed: 0 })
        } else {
            simulate_checked(jobs[i].model, &jobs[i].spec, &checked[i], cancel, progress)
        };
        out.push((i, r));
    };
    if threads == 1 {
        let mut out = Vec::new();
        work(&mut out);
        for (i, r) in out {
            slots[i] = Some(r);
        }
    } else {
        let parts: Vec<Vec<(usize, Result<RunResult>)>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads)
                .map(|_| {
                    s.spawn(|| {
                        let mut out = Vec::new();
                        work(&mut out);
                        out
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_default())
                .collect()
        });
        for (i, r) in parts.into_iter().flatten() {
            slots[i] = Some(r);
        }
    }
    Ok(slots
        .into_iter()
        .map(|s| s.unwrap_or(Err(CoreError::Cancelled { completed: 0 })))
        .collect())
}

#[cfg(test)]
mod tests;
