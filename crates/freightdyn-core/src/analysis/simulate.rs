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
use crate::elements::wheel_rail::{
    RollingSpeed, TrackInputs, WheelRailLaw, WheelsetForces, WheelsetState,
};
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
    /// The same coordinates as fixed arrays for the state gather and the force scatter (`None`
    /// when a coordinate has more than [`GATHER_TERMS`] terms: `rows` are used then).
    gather: Option<WheelsetGather>,
    law: &'a WheelRailLaw,
    /// Distance behind the leading wheelset \[m\] (x_max − x ≥ 0).
    offset: f64,
    /// Whether the element's prepared speed is the previous element's (the same nominal rolling
    /// radius): 1/V and V/r₀ are then not made again.
    shares_speed: bool,
}

/// Most terms of one wheelset coordinate (y, ψ or ϑ) held in a [`WheelsetGather`].
const GATHER_TERMS: usize = 6;

/// A wheelset's three coordinates (y, ψ, ϑ) by their terms in fixed arrays: coordinate a has
/// `len[a]` terms, DOF `index[a][j]` with coefficient `coef[a][j]` (ϑ none without a torsion
/// coordinate), in the order of the model's coordinate.
#[derive(Debug, Clone, Copy)]
struct WheelsetGather {
    index: [[usize; GATHER_TERMS]; 3],
    coef: [[f64; GATHER_TERMS]; 3],
    len: [usize; 3],
}

impl WheelsetGather {
    /// The coordinates `rows`, if none has more than [`GATHER_TERMS`] terms.
    fn new(rows: &[Option<&Sparse>; 3]) -> Option<Self> {
        let mut g = WheelsetGather {
            index: [[0; GATHER_TERMS]; 3],
            coef: [[0.0; GATHER_TERMS]; 3],
            len: [0; 3],
        };
        for (a, row) in rows.iter().enumerate() {
            let row: &[(usize, f64)] = row.map_or(&[], |r| r.as_slice());
            if row.len() > GATHER_TERMS {
                return None;
            }
            for (j, &(i, c)) in row.iter().enumerate() {
                g.index[a][j] = i;
                g.coef[a][j] = c;
            }
            g.len[a] = row.len();
        }
        Some(g)
    }

    /// The wheelset's \[y, ψ, ϑ, ẏ, ψ̇, ϑ̇\] at configuration `q` and velocities `v`: each the sum
    /// of its terms in order (as [`dot`] sums them; 0 for a missing coordinate).
    #[inline(always)]
    fn state(&self, q: &[f64], v: &[f64]) -> [f64; 6] {
        let mut x = [0.0; 6];
        for a in 0..3 {
            let len = self.len[a].min(GATHER_TERMS);
            if len == 0 {
                continue;
            }
            let (mut sq, mut sv) = (-0.0, -0.0);
            for j in 0..len {
                let (i, c) = (self.index[a][j], self.coef[a][j]);
                sq += c * q[i];
                sv += c * v[i];
            }
            x[a] = sq;
            x[3 + a] = sv;
        }
        x
    }

    /// Add the generalised forces `g` on (y, ψ, ϑ) to `qf` along the coordinates' terms.
    #[inline(always)]
    fn scatter(&self, g: &[f64; 3], qf: &mut [f64]) {
        for (a, ga) in g.iter().enumerate() {
            for j in 0..self.len[a].min(GATHER_TERMS) {
                qf[self.index[a][j]] += self.coef[a][j] * ga;
            }
        }
    }
}

/// What an evaluation makes of each wheel/rail element's outputs besides its generalised forces
/// (ordered: each level includes the one before).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
enum WheelOutputs {
    /// The generalised forces alone (the right-hand side's stages).
    #[default]
    Forces,
    /// Each wheel's vertical force and L/V too ([`WheelRailLaw::wheel_loads_into`]): what the
    /// derailment checks read at every step end.
    Loads,
    /// Every contact detail ([`WheelRailLaw::forces_at`]): recorded rows and outputs.
    Details,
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
    /// The accelerations (the first n; padded to whole blocks of four rows for the fused
    /// product, which writes them directly).
    acc: Vec<f64>,
    /// Holding forces of the stuck sliders, by slider index (0 for slipping ones).
    hold: Vec<f64>,
    /// The stuck set the matrices below belong to (true: stuck), and whether they are built.
    stuck_key: Vec<bool>,
    built: bool,
    /// The stuck sliders, slider indices; empty also when their constraints are singular.
    stuck: Vec<usize>,
    /// (I − W·G⁻¹·J_S)·M⁻¹, n × n row-major: the accelerations from the generalised forces
    /// with the stuck sliders' holding forces included (W = M⁻¹·J_Sᵀ, G = J_S·M⁻¹·J_Sᵀ).
    constrained_minv: Vec<f64>,
    /// G⁻¹·J_S·M⁻¹, |S| × n row-major: the holding forces from the generalised forces.
    hold_map: Vec<f64>,
    /// W·G⁻¹, n × |S| row-major: the velocity projection's correction per unit J_S·q̇.
    w_ginv: Vec<f64>,
    /// Work arrays of the factorisation (|S| × |S| and |S| × (n + |S|)).
    g: Vec<f64>,
    rhs: Vec<f64>,
    /// J_S·q̇ of the velocity projection.
    jv: Vec<f64>,
    /// The last forces of each wheel/rail element, in element order: the generalised forces
    /// always, the wheels' vertical forces and L/V or all their details as `outputs` says.
    forces: Vec<WheelsetForces>,
    /// What `forces` holds of the cached evaluation.
    outputs: WheelOutputs,
    /// The nonzero pattern of `constrained_minv`.
    constrained_minv_rows: SparseRows,
    /// The Jenkins elements' product J·q ([`ModelSystem::jenkins_op`]: each one's deflection d
    /// \[m\] or \[rad\] in `jenkins` order, then each one's normal-load coordinate) and their
    /// break-outs F \[N\] or \[N·m\] (dither included), at the time and configuration whose bits
    /// are `jenkins_t`, `jenkins_q` while `jenkins_ready`: made once at a step end for the commit,
    /// and reused by the evaluation there (the events' and the next step's first stage).
    jenkins_prod: Vec<f64>,
    jenkins_cap: Vec<f64>,
    jenkins_ready: bool,
    jenkins_t: u64,
    jenkins_q: Vec<u64>,
    /// The fused product's input after the state, u = \[f, g\].
    u: Vec<f64>,
    /// The first failure of a force law in this run.
    error: Option<CoreError>,
    /// The inputs of the last evaluation (time bits, state bits, discrete-state version) and
    /// whether `acc`, `hold` and `forces` still hold its results.
    cached: bool,
    key_t: u64,
    key_y: Vec<u64>,
    key_version: u64,
}

/// A compiled model running at constant forward speed, as a [`SwitchedSystem`].
pub struct ModelSystem<'a> {
    model: &'a CompiledModel,
    n: usize,
    minv: Vec<f64>,
    /// One-coordinate elements: (coordinate, law).
    scalar: Vec<(&'a Sparse, &'a ScalarLaw)>,
    /// K and C of all springs and dampers among them, their nonzero entries by rows.
    stiffness: SparseRows,
    damping: SparseRows,
    /// Indices into `scalar` of the other (nonlinear) laws.
    nonlinear: Vec<usize>,
    state: Vec<ElementState>,
    /// Indices into `scalar` of the rigid sliders.
    sliders: Vec<usize>,
    /// For each element of `scalar`, its index among the rigid sliders (unused for others).
    slider_of: Vec<usize>,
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
    /// Indices into `scalar` of the Jenkins elements.
    jenkins: Vec<usize>,
    /// For each element of `scalar`, its index among the Jenkins elements (unused for others).
    jenkins_of: Vec<usize>,
    /// The Jenkins elements' laws (`jenkins` order).
    jenkins_terms: JenkinsTerms,
    /// J = \[J_d; J_N\]: the Jenkins elements' deflection coordinates, then their normal-load
    /// coordinates (zero rows for a constant break-out), as one product with q.
    jenkins_op: Panels,
    /// The Jenkins elements' slider positions z \[m\] or \[rad\] (`jenkins` order): their memory.
    jenkins_z: Vec<f64>,
    /// Indices into `scalar` of the nonlinear laws other than Jenkins elements, with their slot in
    /// the fused product's input u.
    other_nonlinear: Vec<(usize, usize)>,
    /// How the products are compiled (chosen once: AVX2 when the CPU has it).
    simd: Simd,
    /// M⁻¹·J_kᵀ of every rigid slider k, slider-major (n each): constant.
    minv_jt: Vec<f64>,
    /// Without rigid sliders (M⁻¹ fixed), the accelerations in one product: q̈ = A·u with
    /// u = \[q, q̇, f (each nonlinear one-coordinate element's force, `nonlinear` order), g (each
    /// wheel/rail element's three generalised forces)\] and A = M⁻¹·\[−K, −C, −J_fᵀ, J_gᵀ\] (the
    /// same forces, M⁻¹ applied once to their coordinates instead of to their sum); q and q̇ are
    /// read from the state itself, f and g from `Scratch::u`.
    fused: Option<Panels>,
    /// Bumped by every change of the discrete state or the inputs (it keys the evaluation cache).
    version: u64,
    /// What the event functions' evaluation makes of the wheels' outputs (their vertical forces
    /// and L/V for a run whose derailment checks read them at every step end: that evaluation is
    /// then the one the checks read, instead of the wheel/rail elements run a second time).
    event_outputs: WheelOutputs,
    /// A time (its bits) whose derailment-check evaluation also makes every contact detail,
    /// because the run records a row there next ([`ModelSystem::set_details_at`]).
    details_at: Option<u64>,
    scratch: RefCell<Scratch>,
}

/// The Jenkins elements' laws as flat arrays for the step loop (`jenkins` order): the same
/// arithmetic as [`ScalarLaw::Jenkins`] with [`crate::elements::scalar::FrictionSurface::at`].
/// Their deflections d and normal-load coordinates s come from one product with
/// [`ModelSystem::jenkins_op`]; the break-out is F = F₀ + μ·max(N₀ + k_N·s, 0) (μ = k_N = 0 for a
/// constant break-out, which leaves F₀ exactly).
#[derive(Debug, Clone, Default)]
struct JenkinsTerms {
    /// Series stiffness k_s \[N/m\] or \[N·m/rad\].
    ks: Vec<f64>,
    /// Constant part of the break-out F₀ \[N\] or \[N·m\].
    break_out: Vec<f64>,
    /// Friction coefficient μ \[-\], static load N₀ \[N\] and load per unit deflection k_N
    /// \[N/m\] of a load-dependent break-out (zero otherwise).
    mu: Vec<f64>,
    n0: Vec<f64>,
    kn: Vec<f64>,
    /// Each element's slot in the fused product's input u = \[f, g\] (its index among `nonlinear`).
    slot: Vec<usize>,
    /// With few elements (fewer than [`JENKINS_DENSE`]) the same product by each row's nonzero
    /// terms in column order: row r of J (deflections, then loads) is
    /// `terms[start[r]..start[r + 1]]`, the same sums as the panels' bit for bit.
    terms: Vec<(usize, f64)>,
    start: Vec<usize>,
    /// Whether the panel product is used (at least [`JENKINS_DENSE`] elements).
    dense: bool,
}

/// From this many Jenkins elements on, their deflections and loads are one panel product (below,
/// each row's few terms cost less than the product's set-up).
const JENKINS_DENSE: usize = 4;

/// How the step loop's products are compiled: for the baseline x86-64 (SSE2) or, chosen once when
/// the system is built if the CPU has it, for AVX2 — the same operations in the same order on
/// wider registers (no fused multiply-add), so the numbers are bit for bit the same.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Simd {
    Baseline,
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Simd {
    fn detect() -> Simd {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            return Simd::Avx2;
        }
        Simd::Baseline
    }
}

#[inline(always)]
fn dot(c: &Sparse, x: &[f64]) -> f64 {
    c.iter().map(|&(i, a)| a * x[i]).sum()
}

/// [`WheelRailLaw::generalised_forces`], kept out of line so that a profile shows the wheel/rail
/// element's cost apart from the assembly around it (one call per element and evaluation).
#[inline(never)]
fn wheel_rail_generalised(
    law: &WheelRailLaw,
    state: &WheelsetState,
    speed: &RollingSpeed,
    inputs: &TrackInputs,
) -> Result<[f64; 3]> {
    law.generalised_forces_at(state, speed, inputs)
}

/// [`WheelRailLaw::wheel_loads_into`] (the wheels' vertical forces and L/V), out of line like
/// [`wheel_rail_generalised`].
#[inline(never)]
fn wheel_rail_loads(
    law: &WheelRailLaw,
    state: &WheelsetState,
    speed: &RollingSpeed,
    inputs: &TrackInputs,
    out: &mut WheelsetForces,
) -> Result<()> {
    law.wheel_loads_into(state, speed, inputs, out)
}

/// [`WheelRailLaw::forces_at`] (with the wheels' details), out of line like
/// [`wheel_rail_generalised`].
#[inline(never)]
fn wheel_rail_forces(
    law: &WheelRailLaw,
    state: &WheelsetState,
    speed: &RollingSpeed,
    inputs: &TrackInputs,
    out: &mut WheelsetForces,
) -> Result<()> {
    law.forces_at(state, speed, inputs, out)
}

/// Whether the values `y` have exactly the bits `key` (equal lengths): four at a time, without a
/// branch inside a group (a hit compares them all; a miss usually ends in the first group).
#[inline(always)]
fn same_bits(key: &[u64], y: &[f64]) -> bool {
    if key.len() != y.len() {
        return false;
    }
    let (kc, kr) = key.split_at(key.len() - key.len() % 4);
    let (yc, yr) = y.split_at(kc.len());
    for (k, v) in kc.chunks_exact(4).zip(yc.chunks_exact(4)) {
        let diff = (k[0] ^ v[0].to_bits())
            | (k[1] ^ v[1].to_bits())
            | (k[2] ^ v[2].to_bits())
            | (k[3] ^ v[3].to_bits());
        if diff != 0 {
            return false;
        }
    }
    kr.iter().zip(yr).fold(0, |d, (k, v)| d | (k ^ v.to_bits())) == 0
}

/// A Jenkins element's force `f` \[N\] or \[N·m\] capped at ±`cap` (`cap` ≥ 0): the selections
/// of `f.clamp(-cap, cap)` (the same result for every such `cap`), without its check of the
/// bounds' order (a branch and a panic path in the inner loop).
#[inline(always)]
fn capped(f: f64, cap: f64) -> f64 {
    let lo = -cap;
    let f = if f < lo { lo } else { f };
    if f > cap {
        cap
    } else {
        f
    }
}

/// a·b of two equal-length dense rows.
#[inline]
fn dense_dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A square matrix by its nonzero entries, row by row in column order: its products with a
/// vector sum the same terms in the same order as the dense rows did, without the zeros (the
/// same numbers but for the sign of an exact zero).
#[derive(Debug, Clone, Default)]
struct SparseRows {
    /// Row i's entries are `start[i]..start[i + 1]`.
    start: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl SparseRows {
    /// With room for an n × n matrix (so that [`SparseRows::set`] never allocates).
    fn with_capacity(n: usize) -> Self {
        SparseRows {
            start: Vec::with_capacity(n + 1),
            cols: Vec::with_capacity(n * n),
            vals: Vec::with_capacity(n * n),
        }
    }

    /// The nonzero pattern and values of the row-major n × n matrix `a`.
    fn set(&mut self, a: &[f64], n: usize) {
        self.start.clear();
        self.cols.clear();
        self.vals.clear();
        self.start.push(0);
        for row in a.chunks_exact(n) {
            for (j, &v) in row.iter().enumerate() {
                if v != 0.0 {
                    self.cols.push(j);
                    self.vals.push(v);
                }
            }
            self.start.push(self.cols.len());
        }
    }

    fn from_dense(a: &[f64], n: usize) -> Self {
        let mut m = SparseRows::with_capacity(n);
        m.set(a, n);
        m
    }

    /// Row i times `x`.
    #[inline(always)]
    fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        let (a, b) = (self.start[i], self.start[i + 1]);
        self.cols[a..b]
            .iter()
            .zip(&self.vals[a..b])
            .map(|(&j, &v)| v * x[j])
            .sum()
    }
}

/// Most blocks of four rows in one panel of [`Panels`] (their sums are kept in registers).
const PANEL_BLOCKS: usize = 6;

/// A matrix by panels of up to [`PANEL_BLOCKS`] blocks of four rows (the rows past the matrix's
/// end are zero), applied to a vector given in two parts x = \[x₀, x₁\]: each panel holds the runs
/// of consecutive columns that have a nonzero entry in any of its rows, in column order, each
/// column's coefficients of all the panel's rows together. out = A·x sums every row's terms in
/// column order (a zero coefficient of a column another row of the panel needs adds an exact
/// zero: the same sums as over the row's own nonzeros, for finite x), all the panel's rows at
/// once — one broadcast of x_j and a multiply and an add per four rows, which the compiler lays
/// out on SSE2 or AVX2 registers alike.
#[derive(Debug, Clone, Default)]
struct Panels {
    panels: Vec<Panel>,
    /// Rows of `out` in [`Panels::apply`] (four times the number of blocks).
    padded_rows: usize,
}

#[derive(Debug, Clone, Default)]
struct Panel {
    /// Number of blocks of four rows (1 to [`PANEL_BLOCKS`]).
    blocks: usize,
    /// Runs of columns: (part of x: 0 or 1, first, end) in that part's indices.
    runs: Vec<(u8, usize, usize)>,
    /// For each column of the runs, in order, its `blocks` groups of four coefficients.
    vals: Vec<[f64; 4]>,
}

impl Panels {
    /// The panels of the row-major r × c matrix `a`, its first `split` columns applied to the
    /// first part of x.
    fn from_dense(a: &[f64], r: usize, c: usize, split: usize) -> Self {
        let blocks = r.div_ceil(4);
        let mut panels = Vec::new();
        let mut first = 0;
        while first < blocks {
            let nb = PANEL_BLOCKS.min(blocks - first);
            let (lo, hi) = (4 * first, 4 * (first + nb));
            let mut p = Panel {
                blocks: nb,
                runs: Vec::new(),
                vals: Vec::new(),
            };
            let nonzero = |j: usize| (lo..hi.min(r)).any(|i| a[i * c + j] != 0.0);
            // A column is kept if it has a nonzero or lies in a short gap (at most MERGE columns
            // from a column with a nonzero on either side): its zeros cost less than starting
            // another run. Runs end at `split` in any case.
            const MERGE: usize = 2;
            let keep: Vec<bool> = (0..c)
                .map(|j| {
                    nonzero(j)
                        || ((j.saturating_sub(MERGE)..j).any(nonzero)
                            && (j + 1..(j + 1 + MERGE).min(c)).any(nonzero))
                })
                .collect();
            let mut open: Option<usize> = None;
            for j in 0..=c {
                let at = |i: usize| if i < r { a[i * c + j] } else { 0.0 };
                let used = j < c && keep[j];
                if let Some(start) = open {
                    if !used || j == split {
                        let (part, off) = if start < split { (0, 0) } else { (1, split) };
                        p.runs.push((part, start - off, j - off));
                        open = None;
                    }
                }
                if used {
                    open.get_or_insert(j);
                    for b in 0..nb {
                        let i = lo + 4 * b;
                        p.vals.push([at(i), at(i + 1), at(i + 2), at(i + 3)]);
                    }
                }
            }
            panels.push(p);
            first += nb;
        }
        Panels {
            panels,
            padded_rows: 4 * blocks,
        }
    }

    /// out = A·\[x0, x1\], `out` of length [`Panels::padded_rows`], compiled as `simd` says.
    #[inline(always)]
    fn apply(&self, simd: Simd, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        match simd {
            // SAFETY: `Simd::Avx2` is made only when the CPU has AVX2 (`Simd::detect`).
            #[cfg(target_arch = "x86_64")]
            Simd::Avx2 => unsafe { self.apply_avx2(x0, x1, out) },
            Simd::Baseline => self.apply_body(x0, x1, out),
        }
    }

    /// [`Panels::apply_body`] on AVX2 registers: four rows per multiply and add, the same
    /// operations in the same order as the baseline's (no fused multiply-add).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn apply_avx2(&self, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        let mut at = 0;
        for p in &self.panels {
            let rows = 4 * p.blocks;
            let o = &mut out[at..at + rows];
            match p.blocks {
                1 => panel_apply_avx2::<1>(p, x0, x1, o),
                2 => panel_apply_avx2::<2>(p, x0, x1, o),
                3 => panel_apply_avx2::<3>(p, x0, x1, o),
                4 => panel_apply_avx2::<4>(p, x0, x1, o),
                5 => panel_apply_avx2::<5>(p, x0, x1, o),
                _ => panel_apply_avx2::<6>(p, x0, x1, o),
            }
            at += rows;
        }
    }

    #[inline(always)]
    fn apply_body(&self, x0: &[f64], x1: &[f64], out: &mut [f64]) {
        let mut at = 0;
        for p in &self.panels {
            let rows = 4 * p.blocks;
            let o = &mut out[at..at + rows];
            match p.blocks {
                1 => panel_apply::<1>(p, x0, x1, o),
                2 => panel_apply::<2>(p, x0, x1, o),
                3 => panel_apply::<3>(p, x0, x1, o),
                4 => panel_apply::<4>(p, x0, x1, o),
                5 => panel_apply::<5>(p, x0, x1, o),
                _ => panel_apply::<6>(p, x0, x1, o),
            }
            at += rows;
        }
    }
}

/// [`panel_apply`] with AVX2 intrinsics: each block's four sums in one register, each column's
/// x_j broadcast, multiplied and added (two roundings per term, as in the baseline).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn panel_apply_avx2<const B: usize>(p: &Panel, x0: &[f64], x1: &[f64], out: &mut [f64]) {
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd,
        _mm256_storeu_pd,
    };
    let mut acc: [__m256d; B] = [_mm256_setzero_pd(); B];
    let mut vals = p.vals.as_slice();
    for &(part, a, b) in &p.runs {
        let x = if part == 0 { &x0[a..b] } else { &x1[a..b] };
        let (run, rest) = vals.split_at(B * x.len());
        for (&xj, v) in x.iter().zip(run.chunks_exact(B)) {
            let xb = _mm256_set1_pd(xj);
            for (acc_b, v_b) in acc.iter_mut().zip(v) {
                // SAFETY: `v_b` is four contiguous f64 (an unaligned load reads exactly them).
                let c = unsafe { _mm256_loadu_pd(v_b.as_ptr()) };
                *acc_b = _mm256_add_pd(*acc_b, _mm256_mul_pd(c, xb));
            }
        }
        vals = rest;
    }
    for (o, a) in out.chunks_exact_mut(4).zip(&acc) {
        // SAFETY: `o` is four contiguous f64 (an unaligned store writes exactly them).
        unsafe { _mm256_storeu_pd(o.as_mut_ptr(), *a) };
    }
}

/// One panel of B blocks: out = Σ_j vals_j·x_j over its runs of columns, column by column.
#[inline(always)]
fn panel_apply<const B: usize>(p: &Panel, x0: &[f64], x1: &[f64], out: &mut [f64]) {
    let mut acc = [[0.0f64; 4]; B];
    let mut vals = p.vals.as_slice();
    for &(part, a, b) in &p.runs {
        let x = if part == 0 { &x0[a..b] } else { &x1[a..b] };
        let (run, rest) = vals.split_at(B * x.len());
        for (&xj, v) in x.iter().zip(run.chunks_exact(B)) {
            for (acc_b, v_b) in acc.iter_mut().zip(v) {
                acc_b[0] += v_b[0] * xj;
                acc_b[1] += v_b[1] * xj;
                acc_b[2] += v_b[2] * xj;
                acc_b[3] += v_b[3] * xj;
            }
        }
        vals = rest;
    }
    for (o, a) in out.chunks_exact_mut(4).zip(&acc) {
        o.copy_from_slice(a);
    }
}

/// Solve the small dense system a·X = B in place (Gaussian elimination with partial pivoting):
/// `a` is m × m, `b` is m × r (row-major) and receives X. False if singular.
fn solve_small(a: &mut [f64], b: &mut [f64], m: usize, r: usize) -> bool {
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
            for j in 0..r {
                b.swap(k * r + j, p * r + j);
            }
        }
        for i in k + 1..m {
            let f = a[i * m + k] / a[k * m + k];
            for j in k..m {
                a[i * m + j] -= f * a[k * m + j];
            }
            for j in 0..r {
                b[i * r + j] -= f * b[k * r + j];
            }
        }
    }
    for i in (0..m).rev() {
        for j in 0..r {
            let mut s = b[i * r + j];
            for l in i + 1..m {
                s -= a[i * m + l] * b[l * r + j];
            }
            b[i * r + j] = s / a[i * m + i];
        }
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
                } => {
                    let rows = [Some(lateral), Some(yaw), torsion.as_ref()];
                    let shares_speed = wheel_rail
                        .last()
                        .is_some_and(|w: &WheelRailTerms<'_>| w.law.same_rolling_speed(element));
                    wheel_rail.push(WheelRailTerms {
                        rows,
                        gather: WheelsetGather::new(&rows),
                        law: element,
                        offset: lead - position,
                        shares_speed,
                    });
                }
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
        let mut slider_of = vec![usize::MAX; scalar.len()];
        for (k, &e) in sliders.iter().enumerate() {
            slider_of[e] = k;
        }
        let k = sliders.len();
        let jenkins: Vec<usize> = scalar
            .iter()
            .enumerate()
            .filter(|(_, (_, l))| matches!(l, ScalarLaw::Jenkins(..)))
            .map(|(i, _)| i)
            .collect();
        let mut jenkins_of = vec![usize::MAX; scalar.len()];
        let nj = jenkins.len();
        let mut jenkins_terms = JenkinsTerms::default();
        let mut jenkins_dense = vec![0.0; 2 * nj * n];
        let mut jenkins_z = vec![0.0; nj];
        for (j, &e) in jenkins.iter().enumerate() {
            jenkins_of[e] = j;
            let (coord, law) = scalar[e];
            if let ScalarLaw::Jenkins(ks, surface) = law {
                for &(i, c) in coord.iter() {
                    jenkins_dense[j * n + i] += c;
                }
                let (mu, n0, kn) = match &surface.load {
                    Some(l) => {
                        for &(i, c) in &l.coordinate {
                            jenkins_dense[(nj + j) * n + i] += c;
                        }
                        (l.friction_coefficient, l.static_load, l.stiffness)
                    }
                    None => (0.0, 0.0, 0.0),
                };
                jenkins_terms.ks.push(*ks);
                jenkins_terms.break_out.push(surface.break_out);
                jenkins_terms.mu.push(mu);
                jenkins_terms.n0.push(n0);
                jenkins_terms.kn.push(kn);
            }
            if let ElementState::Jenkins { slider_position } = law.initial_state() {
                jenkins_z[j] = slider_position;
            }
        }
        let jenkins_op = Panels::from_dense(&jenkins_dense, 2 * nj, n, n);
        jenkins_terms.dense = nj >= JENKINS_DENSE;
        jenkins_terms.start.push(0);
        for row in jenkins_dense.chunks_exact(n.max(1)).take(2 * nj) {
            jenkins_terms.terms.extend(
                row.iter()
                    .enumerate()
                    .filter(|(_, c)| **c != 0.0)
                    .map(|(i, c)| (i, *c)),
            );
            jenkins_terms.start.push(jenkins_terms.terms.len());
        }
        let mut minv_jt = vec![0.0; k * n];
        for (r, &e) in sliders.iter().enumerate() {
            let coord: &Sparse = scalar[e].0;
            for i in 0..n {
                minv_jt[r * n + i] = coord.iter().map(|&(j, c)| minv[i * n + j] * c).sum();
            }
        }
        // The springs and dampers, summed into K and C: Q = −K·q − C·q̇ from all of them.
        let mut linear_kc = vec![0.0; 2 * n * n];
        let mut nonlinear = Vec::new();
        for (e, (coord, law)) in scalar.iter().enumerate() {
            let (block, gain) = match law {
                ScalarLaw::Spring(k) => (0, *k),
                ScalarLaw::Damper(c) => (n * n, *c),
                _ => {
                    nonlinear.push(e);
                    continue;
                }
            };
            for &(i, ci) in coord.iter() {
                for &(j, cj) in coord.iter() {
                    linear_kc[block + i * n + j] += gain * ci * cj;
                }
            }
        }
        let mut other_nonlinear = Vec::new();
        jenkins_terms.slot = vec![0; nj];
        for (r, &e) in nonlinear.iter().enumerate() {
            match jenkins_of[e] {
                usize::MAX => other_nonlinear.push((e, r)),
                j => jenkins_terms.slot[j] = r,
            }
        }
        // Without rigid sliders: A = M⁻¹·[−K, −C, −J_fᵀ, J_gᵀ] over u = [q, q̇, f, g].
        let nnl = nonlinear.len();
        let width = 2 * n + nnl + 3 * wheel_rail.len();
        let fused = sliders.is_empty().then(|| {
            let mut b = vec![0.0; n * width];
            for i in 0..n {
                for j in 0..n {
                    b[i * width + j] = -linear_kc[i * n + j];
                    b[i * width + n + j] = -linear_kc[n * n + i * n + j];
                }
            }
            for (r, &e) in nonlinear.iter().enumerate() {
                for &(i, c) in scalar[e].0.iter() {
                    b[i * width + 2 * n + r] -= c;
                }
            }
            for (k, w) in wheel_rail.iter().enumerate() {
                for (a, row) in w.rows.iter().enumerate() {
                    for &(i, c) in row.iter().flat_map(|r| r.iter()) {
                        b[i * width + 2 * n + nnl + 3 * k + a] += c;
                    }
                }
            }
            let mut a = vec![0.0; n * width];
            for i in 0..n {
                for l in 0..n {
                    let m = minv[i * n + l];
                    if m != 0.0 {
                        for j in 0..width {
                            a[i * width + j] += m * b[l * width + j];
                        }
                    }
                }
            }
            Panels::from_dense(&a, n, width, 2 * n)
        });
        let scratch = Scratch {
            q_force: vec![0.0; n],
            acc: vec![0.0; 4 * n.div_ceil(4)],
            hold: vec![0.0; k],
            stuck_key: vec![true; k],
            built: false,
            stuck: Vec::with_capacity(k),
            constrained_minv: vec![0.0; n * n],
            constrained_minv_rows: SparseRows::with_capacity(n),
            hold_map: Vec::with_capacity(k * n),
            w_ginv: Vec::with_capacity(k * n),
            g: Vec::with_capacity(k * k),
            rhs: Vec::with_capacity(k * (n + k)),
            jv: Vec::with_capacity(k),
            forces: vec![WheelsetForces::default(); wheel_rail.len()],
            outputs: WheelOutputs::Forces,
            u: vec![0.0; width - 2 * n],
            jenkins_prod: vec![0.0; jenkins_op.padded_rows],
            jenkins_cap: vec![0.0; nj],
            jenkins_ready: false,
            jenkins_t: 0,
            jenkins_q: vec![0; n],
            error: None,
            cached: false,
            key_t: 0,
            key_y: vec![0; 2 * n],
            key_version: 0,
        };
        Ok(ModelSystem {
            model,
            n,
            minv,
            scalar,
            stiffness: SparseRows::from_dense(&linear_kc[..n * n], n),
            damping: SparseRows::from_dense(&linear_kc[n * n..], n),
            nonlinear,
            state,
            sliders,
            slider_of,
            direction,
            wheel_rail,
            speed,
            profile: None,
            track: None,
            dither: None,
            forcers: Vec::new(),
            drives,
            jenkins,
            jenkins_of,
            jenkins_terms,
            jenkins_op,
            jenkins_z,
            other_nonlinear,
            simd: Simd::detect(),
            minv_jt,
            fused,
            version: 0,
            event_outputs: WheelOutputs::Forces,
            details_at: None,
            scratch: RefCell::new(scratch),
        })
    }

    /// Make the forward speed follow `profile` instead of the constant speed given to
    /// [`ModelSystem::new`] (`None` returns to it).
    pub fn set_speed_profile(&mut self, profile: Option<SpeedProfile>) {
        self.version += 1;
        self.profile = profile;
    }

    /// Apply the irregularities `samples` at each wheelset with its delay: the leading wheelset
    /// is at track distance `lead_start` \[m\] at t = 0 and advances with the travelled distance
    /// of the speed profile; a wheelset a distance d behind it sees the track at that position
    /// minus d (for a constant speed V, the delay d/V). `None` removes the track inputs.
    pub fn set_track(&mut self, samples: Option<TrackSamples>, lead_start: f64) {
        self.version += 1;
        self.track = samples.map(|samples| TrackState {
            samples,
            lead_start,
        });
    }

    /// Modulate every friction break-out F by 1 + a·sin(ωt): relative amplitude a \[-\] and
    /// angular frequency ω \[rad/s\] (the report's "suspension dither"); `None` removes it.
    pub fn set_dither(&mut self, dither: Option<(f64, f64)>) {
        self.version += 1;
        self.scratch.get_mut().jenkins_ready = false;
        self.dither = dither;
    }

    /// Prescribed forces over time windows (a truck forcer held, then released).
    pub fn set_forcers(&mut self, forcers: Vec<Forcer>) {
        self.version += 1;
        self.forcers = forcers;
    }

    /// Make the event functions' evaluation (at the end of every step of a method with located
    /// events, when the model has rigid sliders) also make each wheel's vertical force and L/V,
    /// for a run that reads them at every step end ([`ModelSystem::wheel_loads`]). The numbers
    /// are the same either way.
    pub fn set_event_details(&mut self, on: bool) {
        self.event_outputs = if on {
            WheelOutputs::Loads
        } else {
            WheelOutputs::Forces
        };
    }

    /// Make [`ModelSystem::wheel_loads`] at exactly time `t` \[s\] (`None`: at no time) evaluate
    /// every contact detail instead of the vertical forces and L/V alone: for a run that checks
    /// the derailment events at a point before it records a row there (the adaptive run's grid
    /// points), so that the row's details come from the same evaluation instead of the wheel/rail
    /// elements run once more. The numbers are the same either way.
    pub fn set_details_at(&mut self, t: Option<f64>) {
        self.details_at = t.map(f64::to_bits);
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

    /// The Jenkins elements' deflections and break-outs at time `t` \[s\] and configuration `q`
    /// into `s.jenkins_prod` and `s.jenkins_cap`, unless they are already there; `keep` marks
    /// them as at this time and configuration (the step end's commit: the evaluation there, the
    /// events' and the next step's first stage, then reuses them).
    #[inline(always)]
    fn jenkins_at(&self, t: f64, q: &[f64], s: &mut Scratch, keep: bool) {
        if s.jenkins_ready
            && s.jenkins_t == t.to_bits()
            && s.jenkins_q.iter().zip(q).all(|(k, x)| *k == x.to_bits())
        {
            return;
        }
        let dither = self.dither_factor(t);
        let jt = &self.jenkins_terms;
        if jt.dense {
            self.jenkins_op
                .apply(self.simd, q, &[], &mut s.jenkins_prod);
        } else {
            for (p, r) in s.jenkins_prod.iter_mut().zip(jt.start.windows(2)) {
                *p = jt.terms[r[0]..r[1]]
                    .iter()
                    .fold(0.0, |sum, &(i, c)| sum + c * q[i]);
            }
        }
        let load = &s.jenkins_prod[jt.ks.len()..];
        for ((((cap, &f0), &mu), (&n0, &kn)), &l) in s
            .jenkins_cap
            .iter_mut()
            .zip(&jt.break_out)
            .zip(&jt.mu)
            .zip(jt.n0.iter().zip(&jt.kn))
            .zip(load)
        {
            *cap = (f0 + mu * (n0 + kn * l).max(0.0)) * dither;
        }
        s.jenkins_ready = keep;
        if keep {
            s.jenkins_t = t.to_bits();
            for (k, x) in s.jenkins_q.iter_mut().zip(q) {
                *k = x.to_bits();
            }
        }
    }

    /// Every Jenkins element's force f = k_s·(d − z), capped at ±F, from `s.jenkins_prod` and
    /// `s.jenkins_cap` (made by [`ModelSystem::jenkins_at`]), into its slot of `u`.
    #[inline(always)]
    fn jenkins_forces(&self, prod: &[f64], caps: &[f64], u: &mut [f64]) {
        let jt = &self.jenkins_terms;
        for ((&slot, &ks), ((&d, &z), &cap)) in jt
            .slot
            .iter()
            .zip(&jt.ks)
            .zip(prod.iter().zip(&self.jenkins_z).zip(caps))
        {
            u[slot] = capped(ks * (d - z), cap);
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
    /// element's details into `wheels` (element order). Evaluates the system once (or reuses
    /// the evaluation of the same time, state and discrete state).
    pub fn outputs(
        &self,
        t: f64,
        y: &[f64],
        element_forces: &mut [f64],
        wheels: &mut [WheelsetForces],
    ) {
        let n = self.n;
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s, WheelOutputs::Details);
        let (q, v) = (&y[..n], &y[n..2 * n]);
        let dither = self.dither_factor(t);
        if !self.jenkins.is_empty() {
            self.jenkins_at(t, q, &mut s, false);
        }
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
                        ScalarLaw::Jenkins(ks, _) => {
                            let j = self.jenkins_of[scalar];
                            let cap = s.jenkins_cap[j];
                            capped(ks * (s.jenkins_prod[j] - self.jenkins_z[j]), cap)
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

    /// The wheel/rail elements' forces of the last evaluation at exactly (`t`, `y`) with the
    /// present discrete state, if it is still held with the wheels' details (element order);
    /// `None` otherwise.
    pub fn cached_wheel_forces(&self, t: f64, y: &[f64]) -> Option<Vec<WheelsetForces>> {
        let s = self.scratch.borrow();
        (self.is_cached(&s, t, y) && s.outputs == WheelOutputs::Details).then(|| s.forces.clone())
    }

    /// The wheel/rail elements' forces at (`t`, `y`) into `wheels` (element order), from the last
    /// evaluation when it was at exactly this time, state and discrete state, else evaluated.
    pub fn wheel_forces(&self, t: f64, y: &[f64], wheels: &mut [WheelsetForces]) {
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s, WheelOutputs::Details);
        wheels.copy_from_slice(&s.forces);
    }

    /// Each wheel's vertical force \[N\] and L/V \[-\] at (`t`, `y`) into `out` (two per
    /// wheel/rail element, in element order, right wheel first), from the last evaluation when it
    /// was at exactly this time, state and discrete state, else evaluated with them (and without
    /// the other contact details, [`WheelRailLaw::wheel_loads_into`]: the same numbers): what the
    /// derailment checks read at every step end.
    pub fn wheel_loads(&self, t: f64, y: &[f64], out: &mut [[f64; 2]]) {
        let mut s = self.scratch.borrow_mut();
        let want = if self.details_at == Some(t.to_bits()) {
            WheelOutputs::Details
        } else {
            WheelOutputs::Loads
        };
        self.evaluate(t, y, &mut s, want);
        for (o, f) in out.chunks_exact_mut(2).zip(&s.forces) {
            o[0] = [f.right.vertical_force, f.right.l_over_v];
            o[1] = [f.left.vertical_force, f.left.l_over_v];
        }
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

    /// Number of Jenkins elements (their slider positions are the model's memory states).
    pub fn jenkins_count(&self) -> usize {
        self.jenkins.len()
    }

    /// The Jenkins elements' slider positions z \[m\] or \[rad\], in element order, into `out`
    /// (length [`ModelSystem::jenkins_count`]).
    pub fn jenkins_positions(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.jenkins_z);
    }

    /// Set the Jenkins elements' slider positions z \[m\] or \[rad\] (element order) before a run.
    pub fn set_jenkins_positions(&mut self, z: &[f64]) {
        for (o, &v) in self.jenkins_z.iter_mut().zip(z) {
            *o = v;
        }
        self.version += 1;
    }

    /// Make the rigid sliders' discrete state consistent with the state `y` before a run: a
    /// slider whose relative velocity exceeds `stuck_below` in magnitude \[m/s\] or \[rad/s\]
    /// slips in its direction, the others stick, and the velocities are projected onto the stuck
    /// sliders' constraints (mass metric). (A new system has every slider stuck; the run's start
    /// inspection then only lets a stuck one break away.)
    pub fn start_sliders_from(&mut self, y: &mut [f64], stuck_below: f64) {
        for k in 0..self.sliders.len() {
            let v = self.relative_velocity(k, y);
            let d = if v.abs() > stuck_below {
                v.signum()
            } else {
                0.0
            };
            self.set_direction(k, d);
        }
        if self.direction.contains(&0.0) {
            self.project(y);
        }
    }

    /// Switch rigid slider `k` to direction `d` (0 stuck, ±1 slipping).
    fn set_direction(&mut self, k: usize, d: f64) {
        if self.direction[k].to_bits() != d.to_bits() {
            self.direction[k] = d;
            self.version += 1;
        }
    }

    /// Whether `s` holds the evaluation at exactly (t, y) with the present discrete state.
    #[inline]
    fn is_cached(&self, s: &Scratch, t: f64, y: &[f64]) -> bool {
        s.cached
            && s.key_version == self.version
            && s.key_t == t.to_bits()
            && same_bits(&s.key_y, y)
    }

    /// Accelerations (into `s.acc`) and holding forces of the stuck sliders (into `s.hold`, by
    /// slider index) at time `t` and state `y`, the wheel/rail elements' generalised forces into
    /// `s.forces` and their wheels' outputs as `want` says. The same inputs (time, state and
    /// discrete state, compared bit for bit) give the same results, so an evaluation that repeats
    /// the last one (the event check at a step's end and the next step's first stage, the
    /// recorded outputs) is taken from it; outputs asked of an evaluation made without them are
    /// added by evaluating the wheel/rail elements alone once more (the same numbers: the force
    /// law is one evaluation whatever it writes out).
    fn evaluate(&self, t: f64, y: &[f64], s: &mut Scratch, want: WheelOutputs) {
        if self.is_cached(s, t, y) {
            if want > s.outputs {
                self.wheel_outputs(t, y, s, want);
            }
            return;
        }
        self.evaluate_uncached(t, y, s, want);
        s.cached = true;
        s.key_version = self.version;
        s.key_t = t.to_bits();
        for (k, v) in s.key_y.iter_mut().zip(y) {
            *k = v.to_bits();
        }
    }

    /// The leading wheelset's track position at time `t` \[m\] (0 without a track): the
    /// per-evaluation part of [`ModelSystem::wheelset_inputs`].
    #[inline(always)]
    fn lead_position(&self, t: f64) -> f64 {
        self.track
            .as_ref()
            .map_or(0.0, |tr| tr.lead_start + self.distance_at(t))
    }

    /// The track inputs at wheelset `k` with the leading wheelset at track position `lead`
    /// \[m\] ([`ModelSystem::lead_position`]) and forward speed `speed` \[m/s\] (zero without
    /// a track): the time's part of the position made once per evaluation.
    #[inline(always)]
    fn wheelset_inputs(&self, k: usize, lead: f64, speed: f64) -> TrackInputs {
        match &self.track {
            None => TrackInputs::default(),
            Some(tr) => {
                let x = lead - self.wheel_rail[k].offset;
                let (values, slope) = tr.samples.at(x);
                TrackInputs {
                    alignment: values[0],
                    alignment_rate: speed * slope,
                    cross_level: values[1],
                    gauge: values[2],
                }
            }
        }
    }

    /// Wheel/rail element `k`'s prepared speed at forward speed `speed` \[m/s\]: `prev` (the
    /// previous element's) when the element shares it, else made (and kept in `prev`).
    #[inline(always)]
    fn rolling_speed(
        &self,
        k: usize,
        speed: f64,
        prev: &mut Option<RollingSpeed>,
    ) -> Result<RollingSpeed> {
        let w = &self.wheel_rail[k];
        if let (true, Some(rs)) = (w.shares_speed, *prev) {
            return Ok(rs);
        }
        let rs = w.law.rolling_speed(speed);
        *prev = rs.as_ref().ok().copied();
        rs
    }

    /// Wheel/rail element `k`'s generalised forces at state (`q`, `v`), prepared speed `speed`
    /// and track inputs `inputs`, with its wheels' outputs into `out` as `want` says.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn wheelset_forces(
        &self,
        k: usize,
        q: &[f64],
        v: &[f64],
        speed: &RollingSpeed,
        inputs: &TrackInputs,
        want: WheelOutputs,
        out: &mut WheelsetForces,
    ) -> Result<[f64; 3]> {
        let state = self.wheelset_state(k, q, v);
        let law = self.wheel_rail[k].law;
        match want {
            WheelOutputs::Forces => wheel_rail_generalised(law, &state, speed, inputs),
            WheelOutputs::Loads => {
                wheel_rail_loads(law, &state, speed, inputs, out).map(|()| out.generalised)
            }
            WheelOutputs::Details => {
                wheel_rail_forces(law, &state, speed, inputs, out).map(|()| out.generalised)
            }
        }
    }

    /// Wheel/rail element `k`'s state at configuration `q` and velocities `v`.
    #[inline(always)]
    fn wheelset_state(&self, k: usize, q: &[f64], v: &[f64]) -> WheelsetState {
        let w = &self.wheel_rail[k];
        if let Some(g) = &w.gather {
            return WheelsetState::from_array(g.state(q, v));
        }
        let mut x = [0.0; 6];
        for (a, row) in w.rows.iter().enumerate() {
            if let Some(row) = row {
                x[a] = dot(row, q);
                x[3 + a] = dot(row, v);
            }
        }
        WheelsetState::from_array(x)
    }

    /// Every wheel/rail element's forces at (t, y) into `forces` (element order) with its wheels'
    /// outputs as `want` says, each element's generalised forces also given to `put` (element
    /// index, forces); false (the first error kept in `error`) when one failed.
    #[inline(always)]
    fn wheelsets(
        &self,
        t: f64,
        y: &[f64],
        forces: &mut [WheelsetForces],
        error: &mut Option<CoreError>,
        want: WheelOutputs,
        mut put: impl FnMut(usize, &[f64; 3]),
    ) -> bool {
        let n = self.n;
        let (q, v) = (&y[..n], &y[n..2 * n]);
        let speed = self.speed_at(t);
        let lead = self.lead_position(t);
        let mut prev = None;
        let mut ok = true;
        for (k, out) in forces.iter_mut().enumerate() {
            let inputs = self.wheelset_inputs(k, lead, speed);
            let result = self
                .rolling_speed(k, speed, &mut prev)
                .and_then(|rs| self.wheelset_forces(k, q, v, &rs, &inputs, want, out));
            match result {
                Ok(g) => {
                    out.generalised = g;
                    put(k, &g);
                }
                Err(e) => {
                    error.get_or_insert(e);
                    ok = false;
                }
            }
        }
        ok
    }

    /// The wheel/rail elements' forces with their wheels' outputs as `want` says at (t, y) into
    /// `s.forces` (for an evaluation made with less).
    fn wheel_outputs(&self, t: f64, y: &[f64], s: &mut Scratch, want: WheelOutputs) {
        self.wheelsets(t, y, &mut s.forces, &mut s.error, want, |_, _| {});
        s.outputs = want;
    }

    /// [`ModelSystem::evaluate_uncached`] without rigid sliders: every force into `s.u`, then the
    /// accelerations as one product ([`ModelSystem::fused`]).
    fn evaluate_fused(&self, op: &Panels, t: f64, y: &[f64], s: &mut Scratch, want: WheelOutputs) {
        let n = self.n;
        let (q, v) = (&y[..n], &y[n..2 * n]);
        if !self.jenkins.is_empty() {
            self.jenkins_at(t, q, s, false);
            self.jenkins_forces(&s.jenkins_prod, &s.jenkins_cap, &mut s.u);
        }
        let u = &mut s.u;
        let nnl = self.nonlinear.len();
        if !self.other_nonlinear.is_empty() {
            let dither = self.dither_factor(t);
            for &(e, slot) in &self.other_nonlinear {
                let (coord, law) = self.scalar[e];
                let cap = law.friction().map_or(0.0, |sf| sf.at(q)) * dither;
                let rate = if law.uses_rate() { dot(coord, v) } else { 0.0 };
                u[slot] = law.force(dot(coord, q), rate, &self.state[e], cap);
            }
        }
        let wr = &mut u[nnl..];
        let ok = self.wheelsets(t, y, &mut s.forces, &mut s.error, want, |k, g| {
            wr[3 * k..3 * k + 3].copy_from_slice(g);
        });
        let failed = !ok;
        s.outputs = want;
        op.apply(self.simd, &y[..2 * n], u, &mut s.acc);
        if failed {
            s.acc[..n].fill(f64::NAN);
            return;
        }
        if self.drives.is_empty() && self.forcers.is_empty() {
            return;
        }
        // Prescribed forces: their generalised forces through M⁻¹ (the constrained inverse mass,
        // which is M⁻¹ without rigid sliders).
        let qf = &mut s.q_force[..n];
        qf.fill(0.0);
        self.add_prescribed(t, qf);
        let qf = &s.q_force[..n];
        for (i, a) in s.acc[..n].iter_mut().enumerate() {
            *a += s.constrained_minv_rows.row_dot(i, qf);
        }
    }

    /// Add the prescribed forces at time `t` \[s\] (the drives and the forcers) to the generalised
    /// forces `qf`.
    fn add_prescribed(&self, t: f64, qf: &mut [f64]) {
        for d in &self.drives {
            let p = d.at(t);
            for &(i, c) in &d.coordinate {
                qf[i] += c * p;
            }
        }
        for f in &self.forcers {
            let p = f.at(t);
            if p != 0.0 {
                for &(i, c) in &f.coordinate {
                    qf[i] += c * p;
                }
            }
        }
    }

    fn evaluate_uncached(&self, t: f64, y: &[f64], s: &mut Scratch, want: WheelOutputs) {
        let n = self.n;
        let (q, v) = (&y[..n], &y[n..2 * n]);
        self.ensure_stuck(s);
        if let Some(op) = &self.fused {
            return self.evaluate_fused(op, t, y, s, want);
        }
        if !self.jenkins.is_empty() {
            self.jenkins_at(t, q, s, false);
        }
        let qf = &mut s.q_force[..n];
        let dither = self.dither_factor(t);
        // Springs and dampers: Q = −K·q − C·q̇.
        for (i, f) in qf.iter_mut().enumerate() {
            *f = -self.stiffness.row_dot(i, q) - self.damping.row_dot(i, v);
        }
        for &e in &self.nonlinear {
            let j = self.jenkins_of[e];
            if j != usize::MAX {
                // A Jenkins element from its flat terms: f = k_s·(d − z) capped at ±F.
                let cap = s.jenkins_cap[j];
                let f = capped(
                    self.jenkins_terms.ks[j] * (s.jenkins_prod[j] - self.jenkins_z[j]),
                    cap,
                );
                for &(i, c) in self.scalar[e].0.iter() {
                    qf[i] -= c * f;
                }
                continue;
            }
            let (coord, law) = self.scalar[e];
            let f = match law {
                ScalarLaw::Coulomb(surface) => {
                    let k = self.slider_of[e];
                    let dir = self.direction[k];
                    if dir == 0.0 {
                        continue;
                    }
                    dir * surface.at(q) * dither
                }
                _ => {
                    let cap = law.friction().map_or(0.0, |sf| sf.at(q)) * dither;
                    let rate = if law.uses_rate() { dot(coord, v) } else { 0.0 };
                    law.force(dot(coord, q), rate, &self.state[e], cap)
                }
            };
            for &(i, c) in coord.iter() {
                qf[i] -= c * f;
            }
        }
        let ok = self.wheelsets(t, y, &mut s.forces, &mut s.error, want, |k, g| {
            let w = &self.wheel_rail[k];
            match &w.gather {
                Some(gather) => gather.scatter(g, qf),
                None => {
                    for (row, ga) in w.rows.iter().zip(g) {
                        if let Some(row) = row {
                            for &(i, c) in row.iter() {
                                qf[i] += c * ga;
                            }
                        }
                    }
                }
            }
        });
        if !ok {
            qf.fill(f64::NAN);
        }
        s.outputs = want;
        self.add_prescribed(t, qf);
        // The accelerations with the stuck sliders' holding forces: the constrained inverse mass
        // times the generalised forces; the holding forces likewise.
        let qf = &s.q_force[..n];
        for (i, a) in s.acc[..n].iter_mut().enumerate() {
            *a = s.constrained_minv_rows.row_dot(i, qf);
        }
        if self.sliders.is_empty() {
            return;
        }
        s.hold.fill(0.0);
        for (&k, row) in s.stuck.iter().zip(s.hold_map.chunks_exact(n)) {
            s.hold[k] = dense_dot(row, qf);
        }
    }

    /// Build the stuck set's matrices (when the set changed since they were built): with S the
    /// stuck sliders, W = M⁻¹·J_Sᵀ and G = J_S·M⁻¹·J_Sᵀ, the holding forces are
    /// h = G⁻¹·J_S·M⁻¹·Q and the accelerations (M⁻¹ − W·G⁻¹·J_S·M⁻¹)·Q. A singular G (dependent
    /// constraints) leaves the sliders without holding forces, as if free.
    fn ensure_stuck(&self, s: &mut Scratch) {
        let n = self.n;
        let same = s.built
            && s.stuck_key
                .iter()
                .zip(&self.direction)
                .all(|(k, d)| *k == (*d == 0.0));
        if same {
            return;
        }
        self.build_stuck(s);
        s.constrained_minv_rows.set(&s.constrained_minv, n);
    }

    /// [`ModelSystem::ensure_stuck`]'s matrices for the present stuck set.
    fn build_stuck(&self, s: &mut Scratch) {
        let n = self.n;
        s.built = true;
        for (k, d) in s.stuck_key.iter_mut().zip(&self.direction) {
            *k = *d == 0.0;
        }
        s.stuck.clear();
        s.stuck
            .extend((0..self.direction.len()).filter(|&k| self.direction[k] == 0.0));
        s.constrained_minv.copy_from_slice(&self.minv);
        s.hold_map.clear();
        s.w_ginv.clear();
        let m = s.stuck.len();
        if m == 0 {
            return;
        }
        // G (m × m) and, as right-hand sides, [J_S·M⁻¹ | I] (m × (n + m)).
        s.g.clear();
        s.rhs.clear();
        for &kr in &s.stuck {
            let coord = self.scalar[self.sliders[kr]].0;
            for &kc in &s.stuck {
                let w = &self.minv_jt[kc * n..(kc + 1) * n];
                s.g.push(coord.iter().map(|&(i, c)| c * w[i]).sum());
            }
            for j in 0..n {
                s.rhs
                    .push(coord.iter().map(|&(i, c)| c * self.minv[i * n + j]).sum());
            }
            for &kc in &s.stuck {
                s.rhs.push(if kc == kr { 1.0 } else { 0.0 });
            }
        }
        let r = n + m;
        if !solve_small(&mut s.g, &mut s.rhs, m, r) {
            s.stuck.clear();
            return;
        }
        // hold_map = G⁻¹·J_S·M⁻¹ (the first n columns); w_ginv = W·G⁻¹ (n × m).
        for row in 0..m {
            s.hold_map.extend_from_slice(&s.rhs[row * r..row * r + n]);
        }
        for i in 0..n {
            for col in 0..m {
                let v: f64 = s
                    .stuck
                    .iter()
                    .enumerate()
                    .map(|(l, &kl)| self.minv_jt[kl * n + i] * s.rhs[l * r + n + col])
                    .sum();
                s.w_ginv.push(v);
            }
        }
        for i in 0..n {
            for j in 0..n {
                let v: f64 = s
                    .stuck
                    .iter()
                    .enumerate()
                    .map(|(l, &kl)| self.minv_jt[kl * n + i] * s.hold_map_at(l, j, n))
                    .sum();
                s.constrained_minv[i * n + j] -= v;
            }
        }
    }

    /// Project the velocities onto the constraints of the stuck sliders (mass metric):
    /// q̇ ← q̇ − W·G⁻¹·J_S·q̇.
    fn project(&self, y: &mut [f64]) {
        let n = self.n;
        let mut s = self.scratch.borrow_mut();
        let s = &mut *s;
        self.ensure_stuck(s);
        let m = s.stuck.len();
        if m == 0 {
            return;
        }
        s.jv.clear();
        for &k in &s.stuck {
            s.jv.push(dot(self.scalar[self.sliders[k]].0, &y[n..2 * n]));
        }
        for i in 0..n {
            let c: f64 = (0..m).map(|l| s.w_ginv[i * m + l] * s.jv[l]).sum();
            y[n + i] -= c;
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
        self.evaluate(t, y, &mut s, WheelOutputs::Forces);
        s.hold[k]
    }

    /// Slider `k` has reached zero relative velocity: stick it (velocities projected onto the
    /// stuck constraints), and if its holding force then exceeds the break-out, let it slip on in
    /// the direction of that force instead (a non-stop reversal), as the one-element
    /// [`crate::elements::friction::Slider::switch`] does.
    fn stick_or_reverse(&mut self, k: usize, t: f64, y: &mut [f64]) {
        self.set_direction(k, 0.0);
        self.project(y);
        let h = self.holding_force(k, t, y);
        if h.abs() > self.break_out(k, t, &y[..self.n]) {
            self.set_direction(k, h.signum());
        }
    }

    /// Switch slider `k` by inspection at (t, y): a stuck one whose holding force exceeds the
    /// break-out slips in its direction; a slipping one whose relative velocity has changed sign
    /// sticks or reverses.
    fn inspect_slider(&mut self, k: usize, t: f64, y: &mut [f64]) {
        if self.direction[k] == 0.0 {
            let h = self.holding_force(k, t, y);
            if h.abs() > self.break_out(k, t, &y[..self.n]) {
                self.set_direction(k, h.signum());
            }
        } else if self.direction[k] * self.relative_velocity(k, y) < 0.0 {
            self.stick_or_reverse(k, t, y);
        }
    }
}

impl Scratch {
    #[inline]
    fn hold_map_at(&self, row: usize, col: usize, n: usize) -> f64 {
        self.hold_map[row * n + col]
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
        self.evaluate(t, y, &mut s, WheelOutputs::Forces);
        dydt[..n].copy_from_slice(&y[n..2 * n]);
        dydt[n..2 * n].copy_from_slice(&s.acc[..n]);
    }

    fn events(&self, t: f64, y: &[f64], values: &mut [f64]) {
        if self.sliders.is_empty() {
            return;
        }
        let mut s = self.scratch.borrow_mut();
        self.evaluate(t, y, &mut s, self.event_outputs);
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
            self.set_direction(index, if h == 0.0 { 1.0 } else { h.signum() });
        } else {
            self.stick_or_reverse(index, t, y);
        }
    }

    fn end_step(&mut self, t: f64, y: &mut [f64], inspect: bool) {
        let n = self.n;
        if !self.jenkins.is_empty() {
            self.jenkins_at(t, &y[..n], &mut self.scratch.borrow_mut(), true);
            let mut moved = false;
            let s = self.scratch.get_mut();
            let jt = &self.jenkins_terms;
            for ((z, &ks), (&d, &cap)) in self
                .jenkins_z
                .iter_mut()
                .zip(&jt.ks)
                .zip(s.jenkins_prod.iter().zip(&s.jenkins_cap))
            {
                // ScalarLaw::commit's rule: the slider moves so that |k_s·(d − z)| ≤ F, i.e. z
                // clamped to [d − F/k_s, d + F/k_s]; a diverged state (NaN) leaves the slider
                // where it was (the run is stopping). Written without branches (the same
                // selections as `f64::clamp`) so that the loop runs on vector registers.
                let reach = cap / ks;
                let (lo, hi) = (d - reach, d + reach);
                let clamped = if *z < lo { lo } else { *z };
                let clamped = if clamped > hi { hi } else { clamped };
                let new = if d.is_finite() & cap.is_finite() {
                    clamped
                } else {
                    *z
                };
                // Whether the slider moved at all (it keys the evaluation cache): exact.
                #[allow(clippy::float_cmp)]
                let changed = new != *z;
                moved |= changed;
                *z = new;
            }
            if moved {
                self.version += 1;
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
    fn same_bits_is_the_elementwise_bit_comparison() {
        // Against the plain definition: every length 0..=11, every position changed to another
        // value, to −0.0 (equal to 0.0 as a number, not in bits) and to NaN, and the lengths apart.
        for len in 0..=11usize {
            let y: Vec<f64> = (0..len).map(|i| 0.25 * i as f64 - 1.0).collect();
            let key: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
            assert!(same_bits(&key, &y));
            for i in 0..len {
                for other in [y[i] + 1.0, -0.0, f64::NAN] {
                    let mut z = y.clone();
                    z[i] = other;
                    let plain = key.iter().zip(&z).all(|(k, v)| *k == v.to_bits());
                    assert_eq!(same_bits(&key, &z), plain, "len {len}, position {i}");
                }
            }
            if len > 0 {
                assert!(!same_bits(&key[..len - 1], &y));
            }
        }
        let zero = [0.0f64.to_bits()];
        assert!(!same_bits(&zero, &[-0.0]));
    }

    #[test]
    fn panels_sum_each_row_in_column_order() {
        // Against the plain definition: row i of A·[x0, x1] summed over its nonzero entries in
        // column order from 0.0 — bit for bit (a panel's extra zeros add exact zeros), for 1 to 7
        // blocks of rows (one and two panels), zero columns, gaps and both parts of x; on the
        // baseline and, when the CPU has it, the AVX2 path.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rand = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for r in [1, 3, 4, 9, 17, 23, 26] {
            let c = 29;
            let split = 11;
            let a: Vec<f64> = (0..r * c)
                .map(|k| {
                    let (i, j) = (k / c, k % c);
                    let v = rand();
                    // Whole zero columns, a row's own zeros, and a gap of two columns.
                    if j == 5 || j == 20 || j == 21 || (i + j) % 3 == 0 {
                        0.0
                    } else {
                        v * 10f64.powi((j % 7) as i32 - 3)
                    }
                })
                .collect();
            let x: Vec<f64> = (0..c).map(|_| rand()).collect();
            let op = Panels::from_dense(&a, r, c, split);
            let mut want = vec![0.0; op.padded_rows];
            for (i, w) in want.iter_mut().enumerate().take(r) {
                let mut sum = 0.0;
                for j in 0..c {
                    if a[i * c + j] != 0.0 {
                        sum += a[i * c + j] * x[j];
                    }
                }
                *w = sum;
            }
            let mut paths = vec![Simd::Baseline];
            if Simd::detect() != Simd::Baseline {
                paths.push(Simd::detect());
            }
            for simd in paths {
                let mut out = vec![f64::NAN; op.padded_rows];
                op.apply(simd, &x[..split], &x[split..], &mut out);
                for (i, (o, w)) in out.iter().zip(&want).enumerate() {
                    assert_eq!(o.to_bits(), w.to_bits(), "{simd:?}, {r} rows, row {i}");
                }
            }
        }
    }

    #[test]
    fn jenkins_products_by_terms_and_by_panels_are_bit_identical() {
        // The Jenkins deflections and loads by each row's terms (few elements) and by the panel
        // product (many) give the same bits: the 9 DOF hopper's ten elements both ways, at
        // configurations with every DOF displaced.
        let model = crate::model::vehicles::vehicle("ln-hopper", 6, "9dof")
            .unwrap()
            .compile()
            .unwrap();
        let n = model.n();
        let mut sys = ModelSystem::new(&model, 20.0, Vec::new()).unwrap();
        assert!(sys.jenkins_count() >= JENKINS_DENSE && sys.jenkins_terms.dense);
        for k in 0..20 {
            let q: Vec<f64> = (0..n)
                .map(|i| 3e-3 * (0.37 * (i * 7 + k) as f64 + 0.1).sin())
                .collect();
            let mut both = Vec::new();
            for dense in [true, false] {
                sys.jenkins_terms.dense = dense;
                let s = sys.scratch.get_mut();
                s.jenkins_ready = false;
                let mut s = sys.scratch.borrow_mut();
                sys.jenkins_at(0.0, &q, &mut s, false);
                let nj = sys.jenkins_count();
                both.push((s.jenkins_prod[..2 * nj].to_vec(), s.jenkins_cap.clone()));
            }
            assert!(both[0].0.iter().any(|d| *d != 0.0));
            for (a, b) in [(&both[0].0, &both[1].0), (&both[0].1, &both[1].1)] {
                for (x, y) in a.iter().zip(b) {
                    assert_eq!(x.to_bits(), y.to_bits(), "configuration {k}");
                }
            }
        }
    }

    #[test]
    fn avx2_and_baseline_runs_are_bit_identical() {
        // The step loop's products compiled for AVX2 and for the baseline give the same bits:
        // the hopper's 9, 17 and 23 DOF models (Jenkins friction, fused product) and the 9 DOF
        // model with rigid sliders (constrained path), semi-implicit Euler and RK4 with events,
        // 2000 steps of 1e-4 s from a 3 mm lateral displacement of the front truck.
        if Simd::detect() == Simd::Baseline {
            eprintln!("no AVX2 on this CPU: only the baseline path exists");
            return;
        }
        for (dofs, rigid) in [
            ("9dof", false),
            ("17dof", false),
            ("23dof", false),
            ("9dof", true),
        ] {
            let mut description = crate::model::vehicles::vehicle("ln-hopper", 6, dofs).unwrap();
            if rigid {
                for e in &mut description.elements {
                    if let crate::model::Element::CoulombFriction {
                        stick_stiffness, ..
                    } = e
                    {
                        *stick_stiffness = None;
                    }
                }
            }
            let model = description.compile().unwrap();
            let n = model.n();
            let dof = model
                .dof_names
                .iter()
                .position(|d| d == "front_truck.lateral")
                .unwrap();
            for method in [Method::SemiImplicitEuler, Method::Rk4Events] {
                let run = |simd: Simd| {
                    let mut sys = ModelSystem::new(&model, 20.0, Vec::new()).unwrap();
                    sys.simd = simd;
                    let mut y = vec![0.0; 2 * n];
                    y[dof] = 3e-3;
                    let mut it =
                        Integrator::new(FixedStep::new(method, 1e-4).unwrap(), &sys).unwrap();
                    it.run(
                        &mut sys,
                        0.0,
                        &mut y,
                        2000,
                        &CancelToken::new(),
                        &mut Discard,
                    )
                    .unwrap();
                    let mut z = vec![0.0; sys.jenkins_count()];
                    sys.jenkins_positions(&mut z);
                    y.extend(z);
                    y
                };
                let (a, b) = (run(Simd::Baseline), run(Simd::detect()));
                assert!(a.iter().any(|v| *v != 0.0));
                for (i, (x, z)) in a.iter().zip(&b).enumerate() {
                    assert_eq!(
                        x.to_bits(),
                        z.to_bits(),
                        "{dofs} rigid {rigid} {method:?} entry {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn step_end_wheel_loads_equal_the_recorded_details_bit_for_bit() {
        // The derailment checks' evaluation makes each wheel's vertical force and L/V only
        // (`wheel_loads`), a recorded row every detail (`outputs`, re-running the wheel/rail
        // elements of an evaluation made with less): the same bits either way round, and the
        // same accelerations as an evaluation with the generalised forces alone; for the hopper's
        // 9 and 23 DOF models (one product) and the 9 DOF with rigid sliders (the assembled
        // forces), every DOF displaced and moving.
        for (dofs, rigid) in [("9dof", false), ("23dof", false), ("9dof", true)] {
            let mut description = crate::model::vehicles::vehicle("ln-hopper", 6, dofs).unwrap();
            if rigid {
                for e in &mut description.elements {
                    if let crate::model::Element::CoulombFriction {
                        stick_stiffness, ..
                    } = e
                    {
                        *stick_stiffness = None;
                    }
                }
            }
            let model = description.compile().unwrap();
            let n = model.n();
            let y: Vec<f64> = (0..2 * n)
                .map(|i| 2e-4 * (0.7 * i as f64 + 0.3).sin())
                .collect();
            let nw = model
                .elements
                .iter()
                .filter(|e| matches!(e, Resolved::WheelRail { .. }))
                .count();
            let details = |sys: &ModelSystem<'_>| {
                let mut forces = vec![0.0; model.elements.len()];
                let mut wheels = vec![WheelsetForces::default(); nw];
                sys.outputs(0.0, &y, &mut forces, &mut wheels);
                wheels
            };
            let loads = |sys: &ModelSystem<'_>| {
                let mut out = vec![[0.0; 2]; 2 * nw];
                sys.wheel_loads(0.0, &y, &mut out);
                out
            };
            let rhs = |sys: &ModelSystem<'_>| {
                let mut d = vec![0.0; 2 * n];
                sys.rhs(0.0, &y, &mut d);
                d.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            };
            // Loads first, then the details of the same evaluation.
            let a = ModelSystem::new(&model, 20.0, Vec::new()).unwrap();
            assert_eq!(a.fused.is_some(), !rigid);
            let loads_a = loads(&a);
            let rhs_a = rhs(&a);
            let wheels_a = details(&a);
            // Details first (a recorded row), then the loads from them.
            let b = ModelSystem::new(&model, 20.0, Vec::new()).unwrap();
            let wheels_b = details(&b);
            let loads_b = loads(&b);
            // The right-hand side alone.
            let c = ModelSystem::new(&model, 20.0, Vec::new()).unwrap();
            assert_eq!(rhs(&c), rhs_a, "{dofs}");
            assert_eq!(format!("{wheels_a:?}"), format!("{wheels_b:?}"), "{dofs}");
            let mut finite = 0;
            for (k, w) in wheels_b.iter().enumerate() {
                for (j, d) in [&w.right, &w.left].into_iter().enumerate() {
                    let bits = [d.vertical_force.to_bits(), d.l_over_v.to_bits()];
                    assert_eq!(loads_a[2 * k + j].map(f64::to_bits), bits, "{dofs} {k} {j}");
                    assert_eq!(loads_b[2 * k + j].map(f64::to_bits), bits, "{dofs} {k} {j}");
                    finite += usize::from(d.vertical_force.is_finite());
                }
            }
            assert_eq!(finite, 2 * nw, "{dofs}: every wheel loaded");
        }
    }

    #[test]
    fn fused_accelerations_equal_the_mass_solve_of_the_element_forces() {
        // The one-product accelerations A·[q, q̇, f, g] against M⁻¹·Q assembled element by element
        // from each element's force (`outputs`) and solved with M's LU factors (no precomputed
        // product), for the hopper's 9, 17 and 23 DOF models off the centre, every DOF displaced
        // and moving; tolerance 1e-12 of the largest acceleration.
        for dofs in ["9dof", "17dof", "23dof"] {
            let model = crate::model::vehicles::vehicle("ln-hopper", 6, dofs)
                .unwrap()
                .compile()
                .unwrap();
            let n = model.n();
            let sys = ModelSystem::new(&model, 20.0, Vec::new()).unwrap();
            assert!(sys.fused.is_some(), "{dofs}: no rigid slider, one product");
            let y: Vec<f64> = (0..2 * n)
                .map(|i| 2e-4 * (0.7 * i as f64 + 0.3).sin())
                .collect();
            let mut d = vec![0.0; 2 * n];
            sys.rhs(0.0, &y, &mut d);
            let mut forces = vec![0.0; model.elements.len()];
            let mut wheels = vec![WheelsetForces::default(); sys.wheelset_count()];
            sys.outputs(0.0, &y, &mut forces, &mut wheels);
            let mut qf = vec![0.0; n];
            let mut w = 0;
            for (e, f) in model.elements.iter().zip(&forces) {
                match e {
                    Resolved::Scalar { coordinate, .. } => {
                        for &(i, c) in coordinate {
                            qf[i] -= c * f;
                        }
                    }
                    Resolved::WheelRail {
                        lateral,
                        yaw,
                        torsion,
                        ..
                    } => {
                        let g = wheels[w].generalised;
                        w += 1;
                        for (row, ga) in [Some(lateral), Some(yaw), torsion.as_ref()].iter().zip(g)
                        {
                            for &(i, c) in row.iter().flat_map(|r| r.iter()) {
                                qf[i] += c * ga;
                            }
                        }
                    }
                }
            }
            let m = DMatrix::from_row_slice(n, n, &model.mass);
            let acc = m.lu().solve(&nalgebra::DVector::from_vec(qf)).unwrap();
            let scale = acc.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            assert!(scale > 0.0);
            assert_eq!(&d[..n], &y[n..]);
            for i in 0..n {
                assert!(
                    (d[n + i] - acc[i]).abs() <= 1e-12 * scale,
                    "{dofs} DOF {i}: {} vs {} (largest {scale})",
                    d[n + i],
                    acc[i]
                );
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
