//! Forced response in the frequency domain: transfer functions of a linearised model to track
//! inputs applied at every wheelset with its delay, response PSDs and RMS values, and the
//! covariance (Lyapunov) computation for a rational input spectrum.
//!
//! # Transfer functions
//!
//! The linearised model M q̈ + C(V) q̇ + K(V) q = Q_u is driven by each track input u through the
//! input gains of the elements that touch the track: the wheel/rail elements' lateral inputs
//! ([`crate::elements::wheel_rail::inputs`]) and, for the vertical profile, scalar elements named
//! as [`ProfileContact`]s whose deflection is their coordinate minus the rail's vertical position
//! (force f = k·(d − z_r) + c·(ḋ − ż_r), so they add Jᵀk·z_r + Jᵀc·ż_r). The wheelset at
//! longitudinal position x_i sees the input the leading one saw τ_i = (x_max − x_i)/V earlier,
//! so for u = e^{iωt}
//!
//! ```text
//!   B(ω) = Σ_i (G_i + iω G_r,i)·e^{−iωτ_i},   X(ω) = (K − ω²M + iωC)⁻¹·B(ω)
//! ```
//!
//! per unit input amplitude at the leading wheelset. Outputs are linear in q, q̇, q̈ and the
//! inputs: a DOF; the acceleration of a body point (x, y, h) — lateral ÿ + h·φ̈ + x·ψ̈ (the
//! point's height h above the body's centre, positive up; roll lowers the right side), vertical
//! z̈ + x·θ̈ + y·φ̈ (z down, pitch lowering the front); a scalar element's force k·d + c·ḋ at its
//! linear gains; a wheel/rail element's lateral force Q_y (creep and gravitational forces of both
//! rails on the wheelset, positive right) and its linear L/V, Q_y/W: the perturbation of the net
//! lateral rail force over the axle load W (the linear element carries neither the unequal split
//! between the wheels nor the normal-force perturbations, so the single-wheel L/V of a flange
//! contact is not a linear quantity).
//!
//! # Random response
//!
//! With the one-sided input cross-spectral matrix S_u(ω) (temporal, S_t(ω) = S(Ω)/V at Ω = ω/V
//! for the spatial spectra of [`crate::track`]) the output PSD is S_y = H·S_u·Hᴴ and its variance
//! ∫ S_y dω. For a rational spectrum given as a shaping filter dz/dx = A z + b w, u = c·z
//! (white noise of unit intensity in distance; one-sided S(Ω) = |c(iΩ − A)⁻¹b|²/π), in time
//! dz/dt = V·A z + √V·b w̃ and the covariance P of the augmented state \[q, q̇, z, x_d\] solves
//! F P + P Fᵀ + L Lᵀ = 0 ([`lyapunov`], Bartels–Stewart on the complex Schur form). The
//! wheelset delays are not finite-dimensional: x_d is a delay line of cascaded diagonal Padé
//! sections tapped at each wheelset's delay ([`DelayApproximation`], module `delay`: all-pass,
//! phase error (p!)²/((2p)!(2p + 1)!)·(ωT)^{2p+1} per section of delay T).

use crate::analysis::linear::{LinearModel, Linearization};
use crate::analysis::modal::C64;
use crate::elements::wheel_rail::{InputGains, WheelRailParams, LATERAL_INPUTS};
use crate::error::{CoreError, Result};
use crate::linalg::lu::{lu_factor_in_place, lu_solve};
use crate::model::compile::{CompiledModel, Resolved, Sparse};
use serde::{Deserialize, Serialize};

/// A track input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackInput {
    /// Lateral alignment of the track centre line y_a \[m\] (its rate included).
    Alignment,
    /// Cross-level \[m\] (height of the left rail over the right one).
    CrossLevel,
    /// Gauge widening \[m\].
    Gauge,
    /// Vertical profile \[m\], positive down (through the [`ProfileContact`]s).
    Profile,
}

impl TrackInput {
    /// The input's name.
    pub fn name(self) -> &'static str {
        match self {
            TrackInput::Alignment => "alignment",
            TrackInput::CrossLevel => "cross_level",
            TrackInput::Gauge => "gauge",
            TrackInput::Profile => "profile",
        }
    }
}

/// A scalar element that rests on the rail: its deflection is its coordinate minus the vertical
/// profile at its position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileContact {
    /// Element name.
    pub element: String,
    /// Longitudinal position, positive forward \[m\].
    pub position: f64,
}

/// Direction of a body-point acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Lateral, positive right.
    Lateral,
    /// Vertical, positive down.
    Vertical,
}

/// One output of the forced response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Output {
    /// A DOF's displacement \[m\] or \[rad\].
    Dof {
        /// DOF name.
        name: String,
    },
    /// The acceleration of a point of a body \[m/s²\].
    Acceleration {
        /// Body name (its `lateral`/`roll`/`yaw` or `vertical`/`pitch`/`roll` DOFs are used, those
        /// it has).
        body: String,
        /// Direction.
        direction: Direction,
        /// Longitudinal offset from the body's centre, positive forward \[m\].
        #[serde(default)]
        x: f64,
        /// Lateral offset, positive right \[m\] (vertical accelerations).
        #[serde(default)]
        y: f64,
        /// Height above the body's centre \[m\] (lateral accelerations).
        #[serde(default)]
        height: f64,
    },
    /// An element's force: a scalar element's k·d + c·ḋ \[N\] or \[N·m\], a wheel/rail element's
    /// lateral force Q_y \[N\].
    Force {
        /// Element name.
        element: String,
    },
    /// A wheel/rail element's linear L/V = Q_y/W \[-\].
    LOverV {
        /// Element name.
        element: String,
    },
}

/// One output row: y = Σ a·q + Σ b·q̇ + Σ c·q̈ + per input and point (d₀ + iω d₁)·u.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    name: String,
    unit: &'static str,
    disp: Sparse,
    vel: Sparse,
    acc: Sparse,
    /// \[input\]\[point\] → (d₀, d₁).
    feed: Vec<Vec<(f64, f64)>>,
}

/// One point of application of an input.
#[derive(Debug, Clone, PartialEq)]
struct Point {
    delay: f64,
    gain: Vec<f64>,
    rate: Vec<f64>,
}

/// A model linearised at one speed with its track inputs and outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedSystem {
    n: usize,
    speed: f64,
    mass: Vec<f64>,
    damping: Vec<f64>,
    stiffness: Vec<f64>,
    inputs: Vec<TrackInput>,
    points: Vec<Vec<Point>>,
    rows: Vec<Row>,
}

/// Transfer functions at a set of angular frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    /// Angular frequencies ω \[rad/s\].
    pub omega: Vec<f64>,
    /// Output names.
    pub outputs: Vec<String>,
    /// Output units (per unit input \[m\]).
    pub units: Vec<&'static str>,
    /// Input names.
    pub inputs: Vec<&'static str>,
    /// H, shape (frequencies, outputs, inputs), row-major: response per unit input amplitude at
    /// the leading wheelset.
    pub values: Vec<C64>,
}

fn bad_arg(msg: String) -> CoreError {
    CoreError::InvalidArgument(msg)
}

fn add(row: &mut Sparse, s: &Sparse, f: f64) {
    for &(i, c) in s {
        if let Some(e) = row.iter_mut().find(|e| e.0 == i) {
            e.1 += f * c;
        } else {
            row.push((i, f * c));
        }
    }
}

fn dot(s: &Sparse, x: &[C64]) -> C64 {
    s.iter()
        .fold(C64::new(0.0, 0.0), |acc, &(i, c)| acc + x[i] * c)
}

/// A one-coordinate element's linear gains (k, c) as the linearisation takes them: its
/// operating point, then any overrides.
fn scalar_gains(
    name: &str,
    law: &crate::elements::ScalarLaw,
    lin: &Linearization,
) -> Result<(f64, f64)> {
    let op = lin.elements.get(name).copied().unwrap_or_default();
    let (k, c) = law.equivalent_gains(
        lin.excitation,
        op.amplitude.unwrap_or(lin.amplitude),
        op.frequency.unwrap_or(lin.frequency),
    )?;
    Ok((
        lin.override_of(name, "stiffness").unwrap_or(k),
        lin.override_of(name, "damping").unwrap_or(c),
    ))
}

/// A wheel/rail element's linear parameters and input gains.
struct WheelRailLinear<'a> {
    rows: Vec<&'a Sparse>,
    k: [[f64; 3]; 3],
    c: [[f64; 3]; 3],
    inputs: InputGains,
    axle_load: f64,
    position: f64,
}

impl ForcedSystem {
    /// Linearise `model` as `lin` says at forward speed `speed` \[m/s\], with track inputs
    /// `inputs`, vertical-profile contacts `profile` and the outputs `outputs` (all DOFs when
    /// empty).
    ///
    /// # Errors
    /// `InvalidInput` for a bad speed; `InvalidArgument` for an unknown DOF, body or element, an
    /// input the model has no element for (a lateral input without wheel/rail elements, the
    /// profile without contacts), an L/V of an element without axle load; the linearisation's
    /// errors.
    pub fn new(
        model: &CompiledModel,
        lin: &Linearization,
        speed: f64,
        inputs: &[TrackInput],
        profile: &[ProfileContact],
        outputs: &[Output],
    ) -> Result<ForcedSystem> {
        let linear: LinearModel = model.linearise(lin)?;
        let mats = linear.matrices(speed)?;
        let n = mats.n;
        if inputs.is_empty() {
            return Err(bad_arg("no track input given".into()));
        }
        // The wheel/rail elements at their linearisation.
        let mut wr: Vec<(usize, WheelRailLinear<'_>)> = Vec::new();
        for (idx, (name, e)) in model.element_names.iter().zip(&model.elements).enumerate() {
            if let Resolved::WheelRail {
                lateral,
                yaw,
                torsion,
                position,
                element,
            } = e
            {
                let p: WheelRailParams =
                    crate::analysis::linear::wheel_rail_linear_params(name, element, lin)?;
                let (k, c) = crate::elements::wheel_rail::wheel_rail_gains(&p, speed);
                let mut rows = vec![lateral, yaw];
                if let Some(t) = torsion {
                    rows.push(t);
                }
                wr.push((
                    idx,
                    WheelRailLinear {
                        rows,
                        k,
                        c,
                        inputs: element.input_gains(&p, speed)?,
                        axle_load: element.axle_load,
                        position: *position,
                    },
                ));
            }
        }
        // Profile contacts.
        let mut contacts = Vec::new();
        for pc in profile {
            let i = model
                .element_names
                .iter()
                .position(|e| *e == pc.element)
                .ok_or_else(|| {
                    bad_arg(format!("profile contact: unknown element {:?}", pc.element))
                })?;
            let Resolved::Scalar { coordinate, law } = &model.elements[i] else {
                return Err(bad_arg(format!(
                    "profile contact {:?} must be a one-coordinate element",
                    pc.element
                )));
            };
            if !pc.position.is_finite() {
                return Err(bad_arg(format!(
                    "profile contact {:?}: position {} m must be finite",
                    pc.element, pc.position
                )));
            }
            let (k, c) = scalar_gains(&pc.element, law, lin)?;
            contacts.push((i, coordinate, k, c, pc.position));
        }
        let lateral_front = wr
            .iter()
            .map(|w| w.1.position)
            .fold(f64::NEG_INFINITY, f64::max);
        let profile_front = contacts
            .iter()
            .map(|c| c.4)
            .fold(f64::NEG_INFINITY, f64::max);
        // Input points.
        let mut points = Vec::new();
        for &input in inputs {
            let mut pts = Vec::new();
            match input {
                TrackInput::Profile => {
                    if contacts.is_empty() {
                        return Err(bad_arg(
                            "the profile input needs profile contacts (a vertical model)".into(),
                        ));
                    }
                    for &(_, coord, k, c, x) in &contacts {
                        let mut gain = vec![0.0; n];
                        let mut rate = vec![0.0; n];
                        for &(j, cj) in coord {
                            gain[j] += k * cj;
                            rate[j] += c * cj;
                        }
                        pts.push(Point {
                            delay: (profile_front - x) / speed,
                            gain,
                            rate,
                        });
                    }
                }
                _ => {
                    if wr.is_empty() {
                        return Err(bad_arg(format!(
                            "the {} input needs wheel/rail elements",
                            input.name()
                        )));
                    }
                    let col = LATERAL_INPUTS
                        .iter()
                        .position(|s| *s == input.name())
                        .unwrap_or(0);
                    for (_, w) in &wr {
                        let mut gain = vec![0.0; n];
                        let mut rate = vec![0.0; n];
                        for (a, ra) in w.rows.iter().enumerate() {
                            for &(j, cj) in *ra {
                                gain[j] += w.inputs.displacement[a][col] * cj;
                                rate[j] += w.inputs.rate[a][col] * cj;
                            }
                        }
                        pts.push(Point {
                            delay: (lateral_front - w.position) / speed,
                            gain,
                            rate,
                        });
                    }
                }
            }
            points.push(pts);
        }
        // Outputs.
        let dof = |name: &str| model.dof_names.iter().position(|d| d == name);
        let mut rows = Vec::new();
        let default: Vec<Output>;
        let outputs = if outputs.is_empty() {
            default = model
                .dof_names
                .iter()
                .map(|d| Output::Dof { name: d.clone() })
                .collect();
            &default
        } else {
            outputs
        };
        let zero_feed = |pts: &Vec<Vec<Point>>| -> Vec<Vec<(f64, f64)>> {
            pts.iter().map(|p| vec![(0.0, 0.0); p.len()]).collect()
        };
        for out in outputs {
            let mut row = Row {
                name: String::new(),
                unit: "",
                disp: Vec::new(),
                vel: Vec::new(),
                acc: Vec::new(),
                feed: zero_feed(&points),
            };
            match out {
                Output::Dof { name } => {
                    let i = dof(name).ok_or_else(|| {
                        bad_arg(format!(
                            "output: unknown DOF {name:?}; the model's DOFs: {}",
                            model.dof_names.join(", ")
                        ))
                    })?;
                    row.name = name.clone();
                    let rot = ["yaw", "roll", "pitch", "warp", "torsion", "axle_torsion"]
                        .iter()
                        .any(|s| name.ends_with(&format!(".{s}")));
                    row.unit = if rot { "rad" } else { "m" };
                    row.disp = vec![(i, 1.0)];
                }
                Output::Acceleration {
                    body,
                    direction,
                    x,
                    y,
                    height,
                } => {
                    let terms: Vec<(&str, f64)> = match direction {
                        Direction::Lateral => {
                            vec![("lateral", 1.0), ("roll", *height), ("yaw", *x)]
                        }
                        Direction::Vertical => vec![("vertical", 1.0), ("pitch", *x), ("roll", *y)],
                    };
                    let mut any = false;
                    for (kind, f) in terms {
                        if let Some(i) = dof(&format!("{body}.{kind}")) {
                            if kind == "lateral" || kind == "vertical" {
                                any = true;
                            }
                            if f != 0.0 {
                                row.acc.push((i, f));
                            }
                        }
                    }
                    if !any {
                        let d = match direction {
                            Direction::Lateral => "lateral",
                            Direction::Vertical => "vertical",
                        };
                        return Err(bad_arg(format!(
                            "output: body {body:?} has no DOF {body}.{d}"
                        )));
                    }
                    row.name = format!(
                        "{body} {} acceleration at x={x} m, y={y} m, h={height} m",
                        match direction {
                            Direction::Lateral => "lateral",
                            Direction::Vertical => "vertical",
                        }
                    );
                    row.unit = "m/s^2";
                }
                Output::Force { element } | Output::LOverV { element } => {
                    let idx = model
                        .element_names
                        .iter()
                        .position(|e| e == element)
                        .ok_or_else(|| bad_arg(format!("output: unknown element {element:?}")))?;
                    let lv = matches!(out, Output::LOverV { .. });
                    match &model.elements[idx] {
                        Resolved::Scalar { coordinate, law } => {
                            if lv {
                                return Err(bad_arg(format!(
                                    "output: L/V needs a wheel/rail element, {element:?} is not"
                                )));
                            }
                            let (k, c) = scalar_gains(element, law, lin)?;
                            add(&mut row.disp, coordinate, k);
                            add(&mut row.vel, coordinate, c);
                            if let Some(ci) = contacts.iter().position(|c| c.0 == idx) {
                                for (ii, input) in inputs.iter().enumerate() {
                                    if *input == TrackInput::Profile {
                                        row.feed[ii][ci] = (-k, -c);
                                    }
                                }
                            }
                            row.name = format!("{element} force");
                            row.unit = "N";
                        }
                        Resolved::WheelRail { .. } => {
                            let (wi, w) = wr
                                .iter()
                                .enumerate()
                                .find(|(_, w)| w.0 == idx)
                                .map(|(i, w)| (i, &w.1))
                                .ok_or_else(|| bad_arg("internal: wheel/rail lookup".into()))?;
                            let scale = if lv {
                                if w.axle_load.is_nan() || w.axle_load <= 0.0 {
                                    return Err(bad_arg(format!(
                                        "output: L/V of {element:?} needs its contact.axle_load"
                                    )));
                                }
                                1.0 / w.axle_load
                            } else {
                                1.0
                            };
                            for (b, rb) in w.rows.iter().enumerate() {
                                add(&mut row.disp, rb, -w.k[0][b] * scale);
                                add(&mut row.vel, rb, -w.c[0][b] * scale);
                            }
                            for (ii, input) in inputs.iter().enumerate() {
                                if *input == TrackInput::Profile {
                                    continue;
                                }
                                let col = LATERAL_INPUTS
                                    .iter()
                                    .position(|s| *s == input.name())
                                    .unwrap_or(0);
                                row.feed[ii][wi] = (
                                    w.inputs.displacement[0][col] * scale,
                                    w.inputs.rate[0][col] * scale,
                                );
                            }
                            row.name = if lv {
                                format!("{element} L/V")
                            } else {
                                format!("{element} lateral force")
                            };
                            row.unit = if lv { "-" } else { "N" };
                        }
                    }
                }
            }
            rows.push(row);
        }
        Ok(ForcedSystem {
            n,
            speed,
            mass: mats.mass,
            damping: mats.damping,
            stiffness: mats.stiffness,
            inputs: inputs.to_vec(),
            points,
            rows,
        })
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Forward speed \[m/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The delays τ_i \[s\] of each input's points of application.
    pub fn delays(&self) -> Vec<Vec<f64>> {
        self.points
            .iter()
            .map(|p| p.iter().map(|q| q.delay).collect())
            .collect()
    }

    /// Output names.
    pub fn output_names(&self) -> Vec<String> {
        self.rows.iter().map(|r| r.name.clone()).collect()
    }

    /// Transfer functions at angular frequencies `omega` \[rad/s\] (≥ 0). Interruptible
    /// (checks the ambient cancel token every 64 frequencies).
    ///
    /// # Errors
    /// `InvalidInput` for a negative or non-finite frequency, `InvalidModel` where the dynamic
    /// stiffness is singular (an undamped resonance hit exactly), `Cancelled`.
    pub fn transfer(&self, omega: &[f64]) -> Result<Transfer> {
        self.transfer_with(omega, |_, _| {})
    }

    /// [`ForcedSystem::transfer`] with a frequency-dependent addition to the dynamic stiffness:
    /// `add(ω, Z)` adds to Z(ω) = K − ω²M + jωC (row-major n×n \[N/m\] and per radian) before
    /// the solve (the statistical linearisation's hysteretic elements,
    /// [`crate::analysis::statlin`]).
    ///
    /// # Errors
    /// As [`ForcedSystem::transfer`].
    pub fn transfer_with(
        &self,
        omega: &[f64],
        mut add: impl FnMut(f64, &mut [C64]),
    ) -> Result<Transfer> {
        let n = self.n;
        let (no, ni) = (self.rows.len(), self.inputs.len());
        let mut values = vec![C64::new(0.0, 0.0); omega.len() * no * ni];
        let mut lu = vec![C64::new(0.0, 0.0); n * n];
        let mut piv = vec![0usize; n];
        let mut rhs = vec![C64::new(0.0, 0.0); n * ni];
        let mut phases: Vec<Vec<C64>> = self
            .points
            .iter()
            .map(|p| vec![C64::new(0.0, 0.0); p.len()])
            .collect();
        for (f, &w) in omega.iter().enumerate() {
            if f % 64 == 0 && crate::cancel::cancelled() {
                return Err(CoreError::Cancelled { completed: f });
            }
            if !(w.is_finite() && w >= 0.0) {
                return Err(CoreError::InvalidInput {
                    name: "omega",
                    value: w,
                    reason: "must be finite and >= 0 [rad/s]",
                });
            }
            let w2 = w * w;
            for (i, z) in lu.iter_mut().enumerate() {
                *z = C64::new(self.stiffness[i] - w2 * self.mass[i], w * self.damping[i]);
            }
            add(w, &mut lu);
            if !lu_factor_in_place(&mut lu, &mut piv, n) {
                return Err(CoreError::InvalidModel(format!(
                    "the dynamic stiffness is singular at omega = {w} rad/s"
                )));
            }
            for (j, pts) in self.points.iter().enumerate() {
                let b = &mut rhs[j * n..(j + 1) * n];
                b.fill(C64::new(0.0, 0.0));
                for (p, pt) in pts.iter().enumerate() {
                    let e = C64::new((w * pt.delay).cos(), -(w * pt.delay).sin());
                    phases[j][p] = e;
                    for ((bi, g), r) in b.iter_mut().zip(&pt.gain).zip(&pt.rate) {
                        *bi += C64::new(*g, w * r) * e;
                    }
                }
                lu_solve(&lu, &piv, n, b);
            }
            let base = f * no * ni;
            for (o, row) in self.rows.iter().enumerate() {
                for j in 0..ni {
                    let x = &rhs[j * n..(j + 1) * n];
                    let mut y = dot(&row.disp, x);
                    if !row.vel.is_empty() {
                        y += dot(&row.vel, x) * C64::new(0.0, w);
                    }
                    if !row.acc.is_empty() {
                        y -= dot(&row.acc, x) * w2;
                    }
                    for (p, &(d0, d1)) in row.feed[j].iter().enumerate() {
                        if d0 != 0.0 || d1 != 0.0 {
                            y += C64::new(d0, w * d1) * phases[j][p];
                        }
                    }
                    values[base + o * ni + j] = y;
                }
            }
        }
        Ok(Transfer {
            omega: omega.to_vec(),
            outputs: self.output_names(),
            units: self.rows.iter().map(|r| r.unit).collect(),
            inputs: self.inputs.iter().map(|i| i.name()).collect(),
            values,
        })
    }

    /// Output variances from the covariance of the model driven by one input through the
    /// shaping filter `filter` (spatial): the Lyapunov equation of the augmented state, with the
    /// wheelset delays approximated by the default delay line ([`DelayApproximation`]: cascaded
    /// (3, 3) Padé sections of at most 0.5 m of track). Outputs with a direct white-noise
    /// feed-through (an acceleration or force that follows the alignment rate) have infinite
    /// variance and come out as +∞.
    ///
    /// # Errors
    /// As [`ForcedSystem::covariance_variances_with`].
    pub fn covariance_variances(&self, filter: &ShapingFilter) -> Result<Vec<f64>> {
        self.covariance_variances_with(filter, &DelayApproximation::default())
    }

    /// [`ForcedSystem::covariance_variances`] with the delays approximated as `delays` says.
    ///
    /// The augmented state is \[q, q̇, z, x_d\]: the filter state z gives u = c·z at the leading
    /// point, the delay line ẋ_d = A_d x_d + b_d u gives each point's u_i = c_i x_d + d_i u and
    /// u̇_i = c_i (A_d x_d + b_d u) + d_i u̇ (u̇ = c(V·A z + √V·b w) carries the white noise w).
    ///
    /// # Errors
    /// `InvalidArgument` when the system has more than one input or a bad delay approximation;
    /// `InvalidModel` for an unstable system (no stationary covariance); the filter's errors.
    pub fn covariance_variances_with(
        &self,
        filter: &ShapingFilter,
        delays: &DelayApproximation,
    ) -> Result<Vec<f64>> {
        filter.check()?;
        if self.inputs.len() != 1 {
            return Err(bad_arg(format!(
                "the covariance computation takes one input, got {}",
                self.inputs.len()
            )));
        }
        let pts = &self.points[0];
        let v = self.speed;
        let line =
            delay::DelayLine::new(&pts.iter().map(|p| p.delay).collect::<Vec<_>>(), v, delays)?;
        let n = self.n;
        let m = filter.b.len();
        let nd = line.states();
        let (zo, xo) = (2 * n, 2 * n + m);
        let s = 2 * n + m + nd;
        let mm = nalgebra::DMatrix::from_row_slice(n, n, &self.mass);
        let chol = mm.cholesky().ok_or_else(|| {
            CoreError::InvalidModel("the mass matrix is not positive definite".into())
        })?;
        let minv = |x: &[f64], cols: usize| -> nalgebra::DMatrix<f64> {
            chol.solve(&nalgebra::DMatrix::from_row_slice(n, cols, x))
        };
        let mk = minv(&self.stiffness, n);
        let mc = minv(&self.damping, n);
        let fa = nalgebra::DMatrix::from_row_slice(m, m, &filter.a) * v;
        let fb = nalgebra::DVector::from_column_slice(&filter.b) * v.sqrt();
        let fc = nalgebra::RowDVector::from_row_slice(&filter.c);
        let ud_z = &fc * &fa;
        let ud_w = (&fc * &fb)[(0, 0)];
        // Each point's u_i and u̇_i as rows over the augmented state, and u̇_i's white-noise gain.
        let mut taps = Vec::with_capacity(pts.len());
        for (c, d) in &line.taps {
            let mut u = nalgebra::RowDVector::<f64>::zeros(s);
            let mut ud = nalgebra::RowDVector::<f64>::zeros(s);
            let cb = if nd > 0 { (c * &line.b)[(0, 0)] } else { 0.0 };
            let ca = if nd > 0 {
                c * &line.a
            } else {
                nalgebra::RowDVector::zeros(0)
            };
            for k in 0..m {
                u[zo + k] = d * fc[k];
                ud[zo + k] = cb * fc[k] + d * ud_z[k];
            }
            for k in 0..nd {
                u[xo + k] = c[k];
                ud[xo + k] = ca[k];
            }
            taps.push((u, ud, d * ud_w));
        }
        let mut f = nalgebra::DMatrix::<f64>::zeros(s, s);
        let mut l = nalgebra::DVector::<f64>::zeros(s);
        for i in 0..n {
            f[(i, n + i)] = 1.0;
            for j in 0..n {
                f[(n + i, j)] = -mk[(i, j)];
                f[(n + i, n + j)] = -mc[(i, j)];
            }
        }
        for (p, (u, ud, w)) in pts.iter().zip(&taps) {
            let mg = minv(&p.gain, 1);
            let mgr = minv(&p.rate, 1);
            for i in 0..n {
                let (g, r) = (mg[(i, 0)], mgr[(i, 0)]);
                if g != 0.0 || r != 0.0 {
                    for j in zo..s {
                        f[(n + i, j)] += g * u[j] + r * ud[j];
                    }
                }
                l[n + i] += r * w;
            }
        }
        for i in 0..m {
            for j in 0..m {
                f[(zo + i, zo + j)] = fa[(i, j)];
            }
            l[zo + i] = fb[i];
        }
        for i in 0..nd {
            for j in 0..nd {
                f[(xo + i, xo + j)] = line.a[(i, j)];
            }
            for k in 0..m {
                f[(xo + i, zo + k)] = line.b[i] * fc[k];
            }
        }
        let q = &l * l.transpose();
        let p = lyapunov(&f, &q)?;
        let mut out = Vec::with_capacity(self.rows.len());
        for row in &self.rows {
            let mut y = nalgebra::RowDVector::<f64>::zeros(s);
            let mut through = 0.0;
            for &(i, c) in &row.disp {
                y[i] += c;
            }
            for &(i, c) in &row.vel {
                y[n + i] += c;
            }
            for &(i, c) in &row.acc {
                for j in 0..s {
                    y[j] += c * f[(n + i, j)];
                }
                through += c * l[n + i];
            }
            for (&(d0, d1), (u, ud, w)) in row.feed[0].iter().zip(&taps) {
                if d0 != 0.0 || d1 != 0.0 {
                    y += u * d0 + ud * d1;
                    through += d1 * w;
                }
            }
            if through.abs() > 1e-12 * (1.0 + y.amax()) {
                out.push(f64::INFINITY);
            } else {
                out.push((&y * &p * y.transpose())[(0, 0)]);
            }
        }
        Ok(out)
    }
}

/// A rational track spectrum as a shaping filter in distance: dz/dx = A z + b w, u = c·z, driven
/// by white noise of unit intensity; its one-sided PSD is S(Ω) = |c(iΩ − A)⁻¹b|²/π
/// \[m²/(rad/m)\]. (First order: A = −α, b = 1, c = σ·√(2α) gives S = (2ασ²/π)/(Ω² + α²) with
/// variance σ².)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapingFilter {
    /// A, m×m row-major \[rad/m\].
    pub a: Vec<f64>,
    /// b (m) \[√(rad/m)\].
    pub b: Vec<f64>,
    /// c (m) \[m\].
    pub c: Vec<f64>,
}

impl ShapingFilter {
    fn check(&self) -> Result<()> {
        let m = self.b.len();
        if m == 0 || self.a.len() != m * m || self.c.len() != m {
            return Err(bad_arg(format!(
                "shaping filter: A must be m×m, b and c of length m (got {} entries of A, {} of \
                 b, {} of c)",
                self.a.len(),
                m,
                self.c.len()
            )));
        }
        if self
            .a
            .iter()
            .chain(&self.b)
            .chain(&self.c)
            .any(|x| !x.is_finite())
        {
            return Err(bad_arg("shaping filter: every entry must be finite".into()));
        }
        Ok(())
    }

    /// The one-sided spatial PSD S(Ω) \[m²/(rad/m)\] at each Ω \[rad/m\].
    ///
    /// # Errors
    /// `InvalidArgument` for inconsistent sizes; `InvalidModel` where iΩ − A is singular.
    pub fn psd(&self, big_omega: &[f64]) -> Result<Vec<f64>> {
        self.check()?;
        let m = self.b.len();
        let mut lu = vec![C64::new(0.0, 0.0); m * m];
        let mut piv = vec![0; m];
        let mut out = Vec::with_capacity(big_omega.len());
        for &w in big_omega {
            for i in 0..m {
                for j in 0..m {
                    lu[i * m + j] = C64::new(-self.a[i * m + j], if i == j { w } else { 0.0 });
                }
            }
            if !lu_factor_in_place(&mut lu, &mut piv, m) {
                return Err(CoreError::InvalidModel(format!(
                    "shaping filter: iΩ − A is singular at Ω = {w} rad/m"
                )));
            }
            let mut x: Vec<C64> = self.b.iter().map(|b| C64::new(*b, 0.0)).collect();
            lu_solve(&lu, &piv, m, &mut x);
            let g = x
                .iter()
                .zip(&self.c)
                .fold(C64::new(0.0, 0.0), |acc, (x, c)| acc + *x * *c);
            out.push(g.norm_sqr() / std::f64::consts::PI);
        }
        Ok(out)
    }
}

/// Output PSDs (frequencies, outputs) from transfer functions and the one-sided input
/// cross-spectral matrix `input_psd` (frequencies × inputs × inputs, row-major; Hermitian at each
/// frequency, S_jk = E\[U_j U_k*\]): S_y = Σ_jk H_j S_jk H_k*.
///
/// # Errors
/// `InvalidArgument` when `input_psd` has the wrong length.
pub fn output_psd(t: &Transfer, input_psd: &[C64]) -> Result<Vec<f64>> {
    let (nf, ni) = (t.omega.len(), t.inputs.len());
    let no = t.outputs.len();
    if input_psd.len() != nf * ni * ni {
        return Err(bad_arg(format!(
            "input PSD has {} entries, expected frequencies × inputs × inputs = {}",
            input_psd.len(),
            nf * ni * ni
        )));
    }
    let mut out = vec![0.0; nf * no];
    for f in 0..nf {
        let s = &input_psd[f * ni * ni..(f + 1) * ni * ni];
        for o in 0..no {
            let h = &t.values[(f * no + o) * ni..(f * no + o + 1) * ni];
            let mut acc = C64::new(0.0, 0.0);
            for j in 0..ni {
                for k in 0..ni {
                    acc += h[j] * s[j * ni + k] * h[k].conj();
                }
            }
            out[f * no + o] = acc.re;
        }
    }
    Ok(out)
}

/// ∫ y dx by the trapezoidal rule over the grid `x` (any spacing).
pub fn trapezoid(x: &[f64], y: &[f64]) -> f64 {
    x.windows(2)
        .zip(y.windows(2))
        .map(|(a, b)| 0.5 * (a[1] - a[0]) * (b[0] + b[1]))
        .sum()
}

/// The solution P of the continuous Lyapunov equation A P + P Aᵀ + Q = 0 (A stable, Q symmetric)
/// by Bartels–Stewart: with the complex Schur form A = U T Uᴴ, T Y + Y Tᴴ = −Uᴴ Q U is solved
/// column by column from the last (each column an upper-triangular system), P = U Y Uᴴ.
///
/// A must be stable (the covariance equation; a stable A makes the solution unique).
///
/// # Errors
/// `InvalidModel` if A has an eigenvalue with Re λ ≥ 0, `InvalidArgument` for non-square or
/// mismatched matrices.
pub fn lyapunov(
    a: &nalgebra::DMatrix<f64>,
    q: &nalgebra::DMatrix<f64>,
) -> Result<nalgebra::DMatrix<f64>> {
    use nalgebra::Complex;
    let n = a.nrows();
    if a.ncols() != n || q.nrows() != n || q.ncols() != n {
        return Err(bad_arg(
            "lyapunov: A and Q must be square and of one size".into(),
        ));
    }
    let ac = a.map(|x| Complex::new(x, 0.0));
    let (u, t) = nalgebra::Schur::new(ac).unpack();
    let f = -(u.adjoint() * q.map(|x| Complex::new(x, 0.0)) * &u);
    let mut y = nalgebra::DMatrix::<Complex<f64>>::zeros(n, n);
    let scale = t.iter().fold(0.0f64, |s, x| s.max(x.norm()));
    if (0..n).any(|i| t[(i, i)].re.is_nan() || t[(i, i)].re >= 0.0) {
        return Err(CoreError::InvalidModel(
            "lyapunov: A is not stable (an eigenvalue with Re >= 0): no stationary covariance"
                .into(),
        ));
    }
    for j in (0..n).rev() {
        // (T + conj(T_jj) I) y_j = f_j − Σ_{k>j} conj(T_jk) y_k
        let mut rhs = f.column(j).clone_owned();
        for k in j + 1..n {
            let c = t[(j, k)].conj();
            for i in 0..n {
                rhs[i] -= c * y[(i, k)];
            }
        }
        let shift = t[(j, j)].conj();
        for i in (0..n).rev() {
            let mut s = rhs[i];
            for k in i + 1..n {
                s -= t[(i, k)] * y[(k, j)];
            }
            let d = t[(i, i)] + shift;
            if d.norm() <= 1e-14 * scale.max(1e-300) {
                return Err(CoreError::InvalidModel(
                    "lyapunov: A has eigenvalues λ_i + conj(λ_j) = 0 (on the imaginary axis); \
                     no stationary covariance"
                        .into(),
                ));
            }
            y[(i, j)] = s / d;
        }
    }
    let p = &u * y * u.adjoint();
    let p = p.map(|z| z.re);
    Ok((&p + p.transpose()) * 0.5)
}

/// [`lyapunov`] on row-major n×n slices: P (row-major) of A P + P Aᵀ + Q = 0.
///
/// # Errors
/// As [`lyapunov`]; `InvalidArgument` for slices that are not n×n.
pub fn lyapunov_row_major(a: &[f64], q: &[f64], n: usize) -> Result<Vec<f64>> {
    if a.len() != n * n || q.len() != n * n {
        return Err(bad_arg(format!(
            "lyapunov: A and Q must have n×n = {} entries, got {} and {}",
            n * n,
            a.len(),
            q.len()
        )));
    }
    let p = lyapunov(
        &nalgebra::DMatrix::from_row_slice(n, n, a),
        &nalgebra::DMatrix::from_row_slice(n, n, q),
    )?;
    Ok(p.transpose().as_slice().to_vec())
}

mod delay;
pub use delay::DelayApproximation;

/// Read access to the assembled system, for analyses that build on it (the statistical
/// linearisation's state covariance, [`crate::analysis::statlin`]).
impl ForcedSystem {
    /// M, C(V), K(V) at this speed, row-major n×n (\[kg\], \[N·s/m\], \[N/m\] and per radian).
    pub fn matrices(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.mass, &self.damping, &self.stiffness)
    }

    /// The points of application of input `input` (index into the inputs given): per point its
    /// delay τ \[s\], the generalised forces per unit input G (n) and per unit input rate G_r (n).
    /// Empty for an index out of range.
    pub fn input_points(&self, input: usize) -> Vec<(f64, &[f64], &[f64])> {
        self.points.get(input).map_or_else(Vec::new, |pts| {
            pts.iter()
                .map(|p| (p.delay, p.gain.as_slice(), p.rate.as_slice()))
                .collect()
        })
    }
}

#[cfg(test)]
mod tests;
