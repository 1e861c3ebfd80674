//! Time-domain simulation of a compiled model from its elements' force laws: the model as a
//! [`SwitchedSystem`] for the fixed-step integrators of [`crate::integrate`].
//!
//! The state is y = \[q, q̇\] (n DOFs each, the second-order layout the semi-implicit method needs).
//! At every evaluation each element gives its force f along its coordinate d = J·q from its own
//! law ([`crate::elements`]); the generalised forces are Q = −Σ Jᵀ·f plus the drives, and
//! q̈ = M⁻¹·Q. No equation of the model is written here.
//!
//! **Rigid sliders** (Coulomb friction without stick compliance) have a discrete state. While
//! slipping with relative velocity of sign s they carry f = s·F. While stuck they carry the
//! holding force that keeps their relative acceleration zero; the holding forces h of all stuck
//! sliders S are found together: with a = M⁻¹·Q the acceleration without them, adding −J_Sᵀ·h
//! gives J_S·M⁻¹·(Q − J_Sᵀ·h) = 0, i.e. (J_S·M⁻¹·J_Sᵀ)·h = J_S·a (the friction module's
//! multi-body rule, `elements::friction`). A stuck slider breaks away when |h| exceeds its
//! break-out F (event g = F − |h|), slipping in the direction of h; a slipping one sticks when
//! its relative velocity reaches zero (event g = s·ḋ), and the velocities are then projected onto
//! the stuck constraints in the mass metric, q̇ ← q̇ − M⁻¹·J_Sᵀ·(J_S·M⁻¹·J_Sᵀ)⁻¹·J_S·q̇.
//! **Jenkins elements** need no event: their slider positions are committed after each step.
//! A friction element whose break-out follows a normal load reads it from the current q.
//!
//! Each wheel/rail element gives its generalised forces from its nonlinear force law
//! ([`crate::elements::wheel_rail::WheelRailLaw::forces`]: per-wheel contact from its geometry,
//! creep by its law). A force law that fails (a displacement beyond the geometry table, a
//! non-finite state) makes the derivatives NaN and is kept: [`ModelSystem::take_error`] returns
//! it, so a run can stop cleanly with its results up to there.
//!
//! **Runs** ([`crate::analysis::run`]) set further inputs on the system before integrating: a
//! time-varying forward speed ([`ModelSystem::set_speed_profile`]), sampled track irregularities
//! applied at each wheelset with its delay ([`ModelSystem::set_track`]), a sinusoidal dither of
//! every friction break-out ([`ModelSystem::set_dither`]) and prescribed forces held over a time
//! window ([`ModelSystem::set_forcers`], the report's hydraulic truck forcer).

use crate::analysis::run::{Forcer, SpeedProfile, TrackSamples};
use crate::elements::scalar::{ElementState, ScalarLaw};
use crate::elements::wheel_rail::{TrackInputs, WheelRailLaw, WheelsetForces, WheelsetState};
use crate::error::{CoreError, Result};
use crate::integrate::SwitchedSystem;
use crate::model::compile::{CompiledModel, Resolved, Sparse};
use nalgebra::DMatrix;
use std::cell::RefCell;
use std::f64::consts::PI;

/// Shape of a drive's time function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveShape {
    /// cos(Ωt).
    Cosine,
    /// A triangle wave between −1 and 1 with its maximum at Ωt = 0.
    Triangle,
}

/// A prescribed force P·w(Ωt) \[N\] or \[N·m\] along a coordinate of the model (a truck forcer, a
/// shaker); it adds +Jᵀ·P·w to the generalised forces.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// The coordinate the force acts along, resolved to DOF indices.
    pub coordinate: Sparse,
    /// Amplitude P \[N\] or \[N·m\].
    pub amplitude: f64,
    /// Angular frequency Ω \[rad/s\].
    pub angular_frequency: f64,
    /// Time function.
    pub shape: DriveShape,
}

impl Drive {
    #[inline]
    fn at(&self, t: f64) -> f64 {
        let w = match self.shape {
            DriveShape::Cosine => (self.angular_frequency * t).cos(),
            DriveShape::Triangle => {
                let p = t * self.angular_frequency * (0.5 / PI);
                let mut frac = p - (p as i64) as f64;
                if frac < 0.0 {
                    frac += 1.0;
                }
                4.0 * (frac - 0.5).abs() - 1.0
            }
        };
        self.amplitude * w
    }
}

struct WheelRailTerms<'a> {
    rows: [Option<&'a Sparse>; 3],
    law: &'a WheelRailLaw,
    /// Distance behind the leading wheelset \[m\] (x_max − x ≥ 0).
    offset: f64,
}

/// Sampled track irregularities with the leading wheelset's track position at t = 0.
struct TrackState {
    samples: TrackSamples,
    /// Track distance of the leading wheelset at t = 0 \[m\].
    lead_start: f64,
}

#[derive(Default)]
struct Scratch {
    q_force: Vec<f64>,
    acc: Vec<f64>,
    /// Holding forces of the stuck sliders, in `stuck` order.
    hold: Vec<f64>,
    stuck: Vec<usize>,
    /// The stuck system (J_S·M⁻¹·J_Sᵀ), row-major, and its right-hand side.
    a: Vec<f64>,
    b: Vec<f64>,
    /// M⁻¹·J_sᵀ of each stuck slider, slider-major (n each).
    minv_j: Vec<f64>,
    /// The last forces of each wheel/rail element, in element order.
    forces: Vec<WheelsetForces>,
    /// The first failure of a force law in this run.
    error: Option<CoreError>,
}

/// A compiled model running at constant forward speed, as a [`SwitchedSystem`].
pub struct ModelSystem<'a> {
    model: &'a CompiledModel,
    n: usize,
    minv: Vec<f64>,
    /// One-coordinate elements: (coordinate, law).
    scalar: Vec<(&'a Sparse, &'a ScalarLaw)>,
    state: Vec<ElementState>,
    /// Indices into `scalar` of the rigid sliders.
    sliders: Vec<usize>,
    /// Slip direction of each rigid slider: 0 stuck, ±1 slipping.
    direction: Vec<f64>,
    wheel_rail: Vec<WheelRailTerms<'a>>,
    speed: f64,
    profile: Option<SpeedProfile>,
    track: Option<TrackState>,
    /// Dither of the break-outs: relative amplitude \[-\] and angular frequency \[rad/s\].
    dither: Option<(f64, f64)>,
    forcers: Vec<Forcer>,
    drives: Vec<Drive>,
    scratch: RefCell<Scratch>,
}

fn dot(c: &Sparse, x: &[f64]) -> f64 {
    c.iter().map(|&(i, a)| a * x[i]).sum()
}

/// Solve the small dense system a·x = b in place (Gaussian elimination with partial pivoting);
/// `b` receives x. False if singular.
fn solve_small(a: &mut [f64], b: &mut [f64], m: usize) -> bool {
    for k in 0..m {
        let p = (k..m)
            .max_by(|&x, &y| a[x * m + k].abs().total_cmp(&a[y * m + k].abs()))
            .unwrap_or(k);
        if a[p * m + k] == 0.0 {
            return false;
        }
        if p != k {
            for j in 0..m {
                a.swap(k * m + j, p * m + j);
            }
            b.swap(k, p);
        }
        for i in k + 1..m {
            let f = a[i * m + k] / a[k * m + k];
            for j in k..m {
                a[i * m + j] -= f * a[k * m + j];
            }
            b[i] -= f * b[k];
        }
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for j in i + 1..m {
            s -= a[i * m + j] * b[j];
        }
        b[i] = s / a[i * m + i];
    }
    true
}

impl<'a> ModelSystem<'a> {
    /// The model at forward speed `speed` \[m/s\] with prescribed forces `drives`, every rigid
    /// slider stuck and every Jenkins slider at its relaxed position.
    pub fn new(model: &'a CompiledModel, speed: f64, drives: Vec<Drive>) -> Result<Self> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(CoreError::InvalidInput {
                name: "speed",
                value: speed,
                reason: "must be finite and > 0",
            });
        }
        let n = model.n();
        for d in &drives {
            for v in [d.amplitude, d.angular_frequency] {
                if !v.is_finite() {
                    return Err(CoreError::InvalidInput {
                        name: "drive",
                        value: v,
                        reason: "a drive's amplitude and angular frequency must be finite",
                    });
                }
            }
            if d.coordinate.iter().any(|&(i, _)| i >= n) {
                return Err(CoreError::InvalidModel(
                    "a drive names a DOF index beyond the model".into(),
                ));
            }
        }
        let m = DMatrix::from_row_slice(n, n, &model.mass);
        let inv = m
            .try_inverse()
            .ok_or_else(|| CoreError::InvalidModel("the mass matrix is not invertible".into()))?;
        let mut minv = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                minv[i * n + j] = inv[(i, j)];
            }
        }
        let mut scalar = Vec::new();
        let mut wheel_rail = Vec::new();
        let lead = model
            .elements
            .iter()
            .filter_map(|e| match e {
                Resolved::WheelRail { position, .. } => Some(*position),
                _ => None,
            })
            .fold(f64::NEG_INFINITY, f64::max);
        for e in &model.elements {
            match e {
                Resolved::Scalar { coordinate, law } => scalar.push((coordinate, law)),
                Resolved::WheelRail {
                    lateral,
                    yaw,
                    torsion,
                    element,
                    position,
                } => wheel_rail.push(WheelRailTerms {
                    rows: [Some(lateral), Some(yaw), torsion.as_ref()],
                    law: element,
                    offset: lead - position,
                }),
            }
        }
        let state = scalar.iter().map(|(_, l)| l.initial_state()).collect();
        let sliders: Vec<usize> = scalar
            .iter()
            .enumerate()
            .filter(|(_, (_, l))| matches!(l, ScalarLaw::Coulomb(_)))
            .map(|(i, _)| i)
            .collect();
        let direction = vec![0.0; sliders.len()];
        let k = sliders.len();
        let scratch = Scratch {
            q_force: vec![0.0; n],
            acc: vec![0.0; n],
            hold: vec![0.0; k],
            stuck: Vec::with_capacity(k),
            a: vec![0.0; k * k],
            b: vec![0.0; k],
            minv_j: vec![0.0; k * n],
            forces: vec![WheelsetForces::default(); wheel_rail.len()],
            error: None,
        };
        Ok(ModelSystem {
            model,
            n,
            minv,
            scalar,
            state,
            sliders,
            direction,
            wheel_rail,
            speed,
            profile: None,
            track: None,
            dither: None,
            forcers: Vec::new(),
            drives,
            scratch: RefCell::new(scratch),
        })
    }

    /// Make the forward speed follow `profile` instead of the constant speed given to
    /// [`ModelSystem::new`] (`None` returns to it).
    pub fn set_speed_profile(&mut self, profile: Option<SpeedProfile>) {
        self.profile = profile;
    }

    /// Apply the irregularities `samples` at each wheelset with its delay: the leading wheelset
    /// is at track distance `lead_start` \[m\] at t = 0 and advances with the travelled distance
    /// of the speed profile; a wheelset a distance d behind it sees the track at that position
    /// minus d (for a constant speed V, the delay d/V). `None` removes the track inputs.
    pub fn set_track(&mut self, samples: Option<TrackSamples>, lead_start: f64) {
        self.track = samples.map(|samples| TrackState {
            samples,
            lead_start,
        });
    }

    /// Modulate every friction break-out F by 1 + a·sin(ωt): relative amplitude a \[-\] and
    /// angular frequency ω \[rad/s\] (the report's "suspension dither"); `None` removes it.
    pub fn set_dither(&mut self, dither: Option<(f64, f64)>) {
        self.dither = dither;
    }

    /// Prescribed forces over time windows (a truck forcer held, then released).
    pub fn set_forcers(&mut self, forcers: Vec<Forcer>) {
        self.forcers = forcers;
    }

    /// Forward speed at time `t` \[m/s\].
    #[inline]
    pub fn speed_at(&self, t: f64) -> f64 {
        self.profile.as_ref().map_or(self.speed, |p| p.speed(t))
    }

    /// Distance travelled by time `t` \[m\].
    #[inline]
    pub fn distance_at(&self, t: f64) -> f64 {
        self.profile
            .as_ref()
            .map_or(self.speed * t, |p| p.distance(t))
    }

    /// Distance of each wheel/rail element's axle behind the leading one \[m\], element order.
    pub fn wheelset_offsets(&self) -> Vec<f64> {
        self.wheel_rail.iter().map(|w| w.offset).collect()
    }

    /// Number of wheel/rail elements.
    pub fn wheelset_count(&self) -> usize {
        self.wheel_rail.len()
    }

    /// The wheel/rail laws, in element order.
    pub fn wheel_rail_laws(&self) -> Vec<&WheelRailLaw> {
        self.wheel_rail.iter().map(|w| w.law).collect()
    }

    /// The track inputs at wheelset `w` at time `t` (zero without a track).
    #[inline]
    fn track_inputs(&self, w: usize, t: f64) -> TrackInputs {
        match &self.track {
            None => TrackInputs::default(),
            Some(tr) => {
                let x = tr.lead_start + self.distance_at(t) - self.wheel_rail[w].offset;
                let (values, slope) = tr.samples.at(x);
                TrackInputs {
                    alignment: values[0],
                    alignment_rate: self.speed_at(t) * slope,
                    cross_level: values[1],
                    gauge: values[2],
                }
            }
        }
    }

    /// The break-out factor of the dither at time `t` \[-\].
    #[inline]
    fn dither_factor(&self, t: f64) -> f64 {
        self.dither.map_or(1.0, |(a, w)| 1.0 + a * (w * t).sin())
    }

    /// Every element's force at (t, y) into `element_forces` (model element order: a
    /// one-coordinate element's force along its coordinate \[N\] or \[N·m\], a stuck slider's
    /// holding force; a wheel/rail element's lateral generalised force \[N\]) and each wheel/rail
    /// element's details into `wheels` (element order). Evaluates the system once.
    pub fn outputs(
        &self,
        t: f64,
        y: &[f64],
        element_forces: &mut [f64],
        wheels: &mut [WheelsetForces],
    ) {
        let n = self.n;
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s);
        let (q, v) = (&y[..n], &y[n..2 * n]);
        let dither = self.dither_factor(t);
        let (mut slider, mut scalar, mut wr) = (0, 0, 0);
        for (out, e) in element_forces.iter_mut().zip(&self.model.elements) {
            match e {
                Resolved::Scalar { .. } => {
                    let (coord, law) = self.scalar[scalar];
                    *out = match law {
                        ScalarLaw::Coulomb(surface) => {
                            let dir = self.direction[slider];
                            let f = if dir == 0.0 {
                                s.hold[slider]
                            } else {
                                dir * surface.at(q) * dither
                            };
                            slider += 1;
                            f
                        }
                        _ => {
                            let cap = law.friction().map_or(0.0, |sf| sf.at(q)) * dither;
                            law.force(dot(coord, q), dot(coord, v), &self.state[scalar], cap)
                        }
                    };
                    scalar += 1;
                }
                Resolved::WheelRail { .. } => {
                    *out = s.forces[wr].generalised[0];
                    wr += 1;
                }
            }
        }
        wheels.copy_from_slice(&s.forces);
    }

    /// The compiled model.
    pub fn model(&self) -> &CompiledModel {
        self.model
    }

    /// The first error a force law raised since the last call (the derivatives were NaN from
    /// then on), taken out.
    pub fn take_error(&self) -> Option<CoreError> {
        self.scratch.borrow_mut().error.take()
    }

    /// Number of rigid sliders.
    pub fn slider_count(&self) -> usize {
        self.sliders.len()
    }

    /// Whether rigid slider `i` (in element order among the rigid sliders) is stuck.
    pub fn is_stuck(&self, i: usize) -> bool {
        self.direction[i] == 0.0
    }

    /// Accelerations (into `s.acc`) and holding forces of the stuck sliders (into `s.hold`, by
    /// slider index) at time `t` and state `y`.
    fn evaluate(&self, t: f64, y: &[f64], s: &mut Scratch) {
        let n = self.n;
        let (q, v) = (&y[..n], &y[n..2 * n]);
        s.q_force.iter_mut().for_each(|x| *x = 0.0);
        let dither = self.dither_factor(t);
        let speed = self.speed_at(t);
        let mut slider = 0;
        for (e, (coord, law)) in self.scalar.iter().enumerate() {
            let f = match law {
                ScalarLaw::Coulomb(surface) => {
                    let dir = self.direction[slider];
                    slider += 1;
                    if dir == 0.0 {
                        continue;
                    }
                    dir * surface.at(q) * dither
                }
                _ => {
                    let cap = law.friction().map_or(0.0, |sf| sf.at(q)) * dither;
                    law.force(dot(coord, q), dot(coord, v), &self.state[e], cap)
                }
            };
            for &(i, c) in coord.iter() {
                s.q_force[i] -= c * f;
            }
        }
        for (k, w) in self.wheel_rail.iter().enumerate() {
            let mut x = [0.0; 6];
            for (a, row) in w.rows.iter().enumerate() {
                if let Some(row) = row {
                    x[a] = dot(row, q);
                    x[3 + a] = dot(row, v);
                }
            }
            let state = WheelsetState::from_array(x);
            let inputs = self.track_inputs(k, t);
            let failed = w.law.forces(&state, speed, &inputs, &mut s.forces[k]).err();
            if let Some(e) = failed {
                s.error.get_or_insert(e);
                s.q_force.iter_mut().for_each(|f| *f = f64::NAN);
                continue;
            }
            for (a, row) in w.rows.iter().enumerate() {
                if let Some(row) = row {
                    for &(i, c) in row.iter() {
                        s.q_force[i] += c * s.forces[k].generalised[a];
                    }
                }
            }
        }
        for d in &self.drives {
            let p = d.at(t);
            for &(i, c) in &d.coordinate {
                s.q_force[i] += c * p;
            }
        }
        for f in &self.forcers {
            let p = f.at(t);
            if p != 0.0 {
                for &(i, c) in &f.coordinate {
                    s.q_force[i] += c * p;
                }
            }
        }
        for i in 0..n {
            s.acc[i] = (0..n).map(|j| self.minv[i * n + j] * s.q_force[j]).sum();
        }
        // Holding forces of the stuck sliders, solved together: (J_S·M⁻¹·J_Sᵀ)·h = J_S·a.
        s.hold.iter_mut().for_each(|h| *h = 0.0);
        let acc = std::mem::take(&mut s.acc);
        let m = self.solve_stuck(s, &acc);
        s.acc = acc;
        for r in 0..m {
            let h = s.b[r];
            s.hold[s.stuck[r]] = h;
            for i in 0..n {
                s.acc[i] -= s.minv_j[r * n + i] * h;
            }
        }
    }

    /// With S the stuck sliders (listed into `s.stuck`), solve (J_S·M⁻¹·J_Sᵀ)·x = J_S·`u` into
    /// `s.b` (and M⁻¹·J_sᵀ of each into `s.minv_j`); returns |S|, or 0 when none is stuck or the
    /// system is singular.
    fn solve_stuck(&self, s: &mut Scratch, u: &[f64]) -> usize {
        let n = self.n;
        s.stuck.clear();
        s.stuck
            .extend((0..self.direction.len()).filter(|&k| self.direction[k] == 0.0));
        let m = s.stuck.len();
        for (r, &k) in s.stuck.iter().enumerate() {
            let coord = self.scalar[self.sliders[k]].0;
            for i in 0..n {
                s.minv_j[r * n + i] = coord.iter().map(|&(j, c)| self.minv[i * n + j] * c).sum();
            }
        }
        for (r, &k) in s.stuck.iter().enumerate() {
            let coord = self.scalar[self.sliders[k]].0;
            s.b[r] = dot(coord, u);
            for col in 0..m {
                s.a[r * m + col] = coord.iter().map(|&(i, c)| c * s.minv_j[col * n + i]).sum();
            }
        }
        if m > 0 && solve_small(&mut s.a[..m * m], &mut s.b[..m], m) {
            m
        } else {
            0
        }
    }

    /// Project the velocities onto the constraints of the stuck sliders (mass metric).
    fn project(&self, y: &mut [f64]) {
        let n = self.n;
        let mut s = self.scratch.borrow_mut();
        let s = &mut *s;
        let m = self.solve_stuck(s, &y[n..2 * n]);
        for r in 0..m {
            for i in 0..n {
                y[n + i] -= s.minv_j[r * n + i] * s.b[r];
            }
        }
    }

    /// Break-out of slider `k` at time `t` and configuration `q` \[N\] (dither included).
    fn break_out(&self, k: usize, t: f64, q: &[f64]) -> f64 {
        self.scalar[self.sliders[k]]
            .1
            .friction()
            .map_or(0.0, |sf| sf.at(q))
            * self.dither_factor(t)
    }

    fn relative_velocity(&self, k: usize, y: &[f64]) -> f64 {
        dot(self.scalar[self.sliders[k]].0, &y[self.n..2 * self.n])
    }

    /// The holding force of slider `k` with the present discrete states at (t, y) \[N\].
    fn holding_force(&self, k: usize, t: f64, y: &[f64]) -> f64 {
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s);
        s.hold[k]
    }

    /// Slider `k` has reached zero relative velocity: stick it (velocities projected onto the
    /// stuck constraints), and if its holding force then exceeds the break-out, let it slip on in
    /// the direction of that force instead (a non-stop reversal), as the one-element
    /// [`crate::elements::friction::Slider::switch`] does.
    fn stick_or_reverse(&mut self, k: usize, t: f64, y: &mut [f64]) {
        self.direction[k] = 0.0;
        self.project(y);
        let h = self.holding_force(k, t, y);
        if h.abs() > self.break_out(k, t, &y[..self.n]) {
            self.direction[k] = h.signum();
        }
    }

    /// Switch slider `k` by inspection at (t, y): a stuck one whose holding force exceeds the
    /// break-out slips in its direction; a slipping one whose relative velocity has changed sign
    /// sticks or reverses.
    fn inspect_slider(&mut self, k: usize, t: f64, y: &mut [f64]) {
        if self.direction[k] == 0.0 {
            let h = self.holding_force(k, t, y);
            if h.abs() > self.break_out(k, t, &y[..self.n]) {
                self.direction[k] = h.signum();
            }
        } else if self.direction[k] * self.relative_velocity(k, y) < 0.0 {
            self.stick_or_reverse(k, t, y);
        }
    }
}

impl SwitchedSystem for ModelSystem<'_> {
    fn dim(&self) -> usize {
        2 * self.n
    }

    fn event_count(&self) -> usize {
        self.sliders.len()
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.n;
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s);
        dydt[..n].copy_from_slice(&y[n..2 * n]);
        dydt[n..2 * n].copy_from_slice(&s.acc);
    }

    fn events(&self, t: f64, y: &[f64], values: &mut [f64]) {
        if self.sliders.is_empty() {
            return;
        }
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s);
        for (k, value) in values.iter_mut().enumerate().take(self.sliders.len()) {
            *value = if self.direction[k] == 0.0 {
                self.break_out(k, t, &y[..self.n]) - s.hold[k].abs()
            } else {
                self.direction[k] * self.relative_velocity(k, y)
            };
        }
    }

    fn on_event(&mut self, index: usize, t: f64, y: &mut [f64]) {
        if self.direction[index] == 0.0 {
            let h = self.holding_force(index, t, y);
            self.direction[index] = if h == 0.0 { 1.0 } else { h.signum() };
        } else {
            self.stick_or_reverse(index, t, y);
        }
    }

    fn end_step(&mut self, t: f64, y: &mut [f64], inspect: bool) {
        let n = self.n;
        for (e, (coord, law)) in self.scalar.iter().enumerate() {
            if let ScalarLaw::Jenkins(_, surface) = law {
                let cap = surface.at(&y[..n]) * self.dither_factor(t);
                let d = dot(coord, &y[..n]);
                // A diverged state (NaN) leaves the slider where it was: the run is stopping.
                if d.is_finite() && cap.is_finite() {
                    law.commit(d, &mut self.state[e], cap);
                }
            }
        }
        if inspect {
            for k in 0..self.sliders.len() {
                self.inspect_slider(k, t, y);
            }
        }
    }

    fn second_order_states(&self) -> usize {
        self.n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{Discard, FixedStep, Integrator, Method};
    use crate::model::Model;
    use crate::testsystems::wheelset::{BenchWheelset, Forcing, WheelsetParams};
    use crate::CancelToken;

    fn run<S: SwitchedSystem>(system: &mut S, y: &mut [f64], method: Method, steps: usize) {
        let mut it = Integrator::new(FixedStep::new(method, 2e-4).unwrap(), system).unwrap();
        it.run(system, 0.0, y, steps, &CancelToken::new(), &mut Discard)
            .unwrap();
    }

    #[test]
    fn the_model_reproduces_the_hand_written_benchmark_wheelset() {
        // Two independent sets of equations of one system: the hand-written benchmark and the
        // model through its elements' force laws, the slider's stick/slip found by each.
        let compiled = Model::from_toml(crate::testsystems::wheelset::BENCH_WHEELSET_TOML)
            .unwrap()
            .compile()
            .unwrap();
        for (forcing, shape) in [
            (Forcing::Triangle, DriveShape::Triangle),
            (Forcing::Cosine, DriveShape::Cosine),
        ] {
            let params = WheelsetParams {
                forcing,
                ..WheelsetParams::default()
            };
            let drive = Drive {
                coordinate: vec![(0, 1.0)],
                amplitude: params.force_amplitude,
                angular_frequency: params.angular_frequency,
                shape,
            };
            for method in [Method::Rk4Events, Method::SemiImplicitEuler] {
                let mut bench = BenchWheelset::new(&params);
                let mut model =
                    ModelSystem::new(&compiled, params.speed, vec![drive.clone()]).unwrap();
                let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
                for _ in 0..4 {
                    run(&mut bench, &mut a, method, 2500);
                    run(&mut model, &mut b, method, 2500);
                    for (x, z) in a.iter().zip(&b) {
                        assert!(
                            (x - z).abs() <= 1e-9 * x.abs().max(1e-6),
                            "{method:?}: {a:?} vs {b:?}"
                        );
                    }
                    assert_eq!(
                        bench.slider().state() == crate::elements::friction::SlipState::Stick,
                        model.is_stuck(0)
                    );
                }
            }
        }
    }

    #[test]
    fn free_vibration_follows_the_eigen_solution() {
        // Linear check: a damped two-DOF chain started in the real part of its least-damped mode;
        // after ten periods the simulated state equals Re(v·e^{λt}) of the eigen analysis.
        let text = r#"
name = "chain"
[[bodies]]
name = "a"
dofs = [{ kind = "lateral", inertia = 10.0 }]
[[bodies]]
name = "b"
dofs = [{ kind = "lateral", inertia = 4.0 }]
[[elements]]
type = "spring"
name = "ka"
deflection = { "a.lateral" = 1.0 }
stiffness = 4.0e4
[[elements]]
type = "spring"
name = "kab"
deflection = { "b.lateral" = 1.0, "a.lateral" = -1.0 }
stiffness = 1.0e4
[[elements]]
type = "damper"
name = "cab"
deflection = { "b.lateral" = 1.0, "a.lateral" = -1.0 }
damping = 8.0
"#;
        let compiled = Model::from_toml(text).unwrap().compile().unwrap();
        let lin = crate::analysis::linear::Linearization::default();
        let lambda = compiled.rightmost_eigenvalue(1.0, &lin).unwrap();
        let modes = compiled.modes(&[1.0], &lin, None).unwrap();
        let m = 4;
        let j = (0..m)
            .find(|&j| (modes.eigenvalues[j] - lambda).norm() < 1e-9 * lambda.norm())
            .unwrap();
        // The mode scaled so that its first entry is 1 (the state is [q, q̇], all from v).
        let v: Vec<_> = (0..m)
            .map(|row| modes.eigenvectors[row * m + j] / modes.eigenvectors[j])
            .collect();
        let amplitude = 1e-3;
        let duration = 10.0 * 2.0 * PI / lambda.im;
        let growth = (lambda * duration).exp();
        // RK4's global error falls as h⁴: the error at h and h/2, and their ratio (≈ 16).
        let error = |h: f64| {
            let mut y = [0.0; 4];
            for (yi, vi) in y.iter_mut().zip(&v) {
                *yi = amplitude * vi.re;
            }
            let mut system = ModelSystem::new(&compiled, 1.0, Vec::new()).unwrap();
            let steps = (duration / h).round() as usize;
            let mut it = Integrator::new(
                FixedStep::new(Method::Rk4, duration / steps as f64).unwrap(),
                &system,
            )
            .unwrap();
            it.run(
                &mut system,
                0.0,
                &mut y,
                steps,
                &CancelToken::new(),
                &mut Discard,
            )
            .unwrap();
            y.iter()
                .zip(&v)
                .map(|(yi, vi)| (yi - amplitude * (vi * growth).re).abs())
                .fold(0.0f64, f64::max)
        };
        let (coarse, fine) = (error(4e-4), error(2e-4));
        assert!(coarse < 1e-5 * amplitude, "error {coarse}");
        let ratio = coarse / fine;
        assert!(
            (12.0..20.0).contains(&ratio),
            "h⁴ convergence: ratio {ratio}"
        );
    }
}
