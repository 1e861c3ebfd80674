//! The wheel/rail geometry of the element: each wheel's contact as a function of its own
//! displacement relative to its rail, from the element's numbers (a cone on knife-edge rails) or
//! from tabulated constraint functions (piecewise-linear interpolation, as the describing
//! functions of [`freightdyn_contact::geometry::quasilinear`] read them), and the describing
//! functions of those tables at an operating amplitude.

use super::WheelRailParams;
use crate::analysis::linear::Excitation;
use crate::error::{CoreError, Result};
use crate::model::ConstraintFunctions;
use freightdyn_contact::geometry::quasilinear;

/// The geometry numbers of the linear element from tabulated constraint functions: their
/// describing functions at amplitude (or RMS) `amplitude` \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometryGains {
    /// Equivalent conicity λ = N_Δr/2 \[-\].
    pub conicity: f64,
    /// Gravitational stiffness k_gy = −N_(Q_y) \[N/m\].
    pub gravitational_stiffness: f64,
    /// Slope of the contact-angle difference N_(δR−δL) \[rad/m\].
    pub contact_angle_slope: f64,
    /// Slope of the roll constraint N_φ \[rad/m\].
    pub roll_slope: f64,
}

/// Describing functions of the constraint functions `g` for `excitation` at amplitude (or RMS)
/// `amplitude` \[m\] (sinusoidal: Gelb & Vander Velde's first-harmonic gain; Gaussian: E\[y f\]/σ²).
///
/// # Errors
/// The contact crate's `InvalidInput` for an amplitude beyond the table or a bad table.
pub fn geometry_gains(
    g: &ConstraintFunctions,
    excitation: Excitation,
    amplitude: f64,
) -> Result<GeometryGains> {
    if excitation == Excitation::Sinusoidal {
        // The four tables share y: one walk of the table (bit for bit the single-table DFs).
        let [dr, dd, roll, force] = quasilinear::sinusoidal_dfs(
            &g.y,
            [
                &g.delta_r,
                &g.contact_angle_difference,
                &g.roll,
                &g.lateral_force,
            ],
            amplitude,
        )?;
        return Ok(GeometryGains {
            conicity: 0.5 * dr,
            contact_angle_slope: dd,
            roll_slope: roll,
            gravitational_stiffness: -force,
        });
    }
    let df = |f: &[f64]| match excitation {
        Excitation::Sinusoidal => quasilinear::sinusoidal_df(&g.y, f, amplitude),
        Excitation::Gaussian => quasilinear::gaussian_df(&g.y, f, amplitude),
    };
    Ok(GeometryGains {
        conicity: 0.5 * df(&g.delta_r)?,
        contact_angle_slope: df(&g.contact_angle_difference)?,
        roll_slope: df(&g.roll)?,
        gravitational_stiffness: -df(&g.lateral_force)?,
    })
}

/// Gaussian describing functions of the constraint functions `g` at RMS `sigma` \[m\] with the
/// table continued beyond its ends by holding the end values
/// ([`quasilinear::gaussian_df_held`]): defined for every σ > 0, for statistical linearisation
/// where the response reaches beyond the table. The simulated element has no law there (a
/// wheelset beyond its table is a divergence event), so this continuation is a model of the
/// expectation, to be stated with the results.
///
/// # Errors
/// The contact crate's `InvalidInput` for a bad table or σ.
pub fn geometry_gains_gaussian_held(g: &ConstraintFunctions, sigma: f64) -> Result<GeometryGains> {
    let df = |f: &[f64]| quasilinear::gaussian_df_held(&g.y, f, sigma);
    Ok(GeometryGains {
        conicity: 0.5 * df(&g.delta_r)?,
        contact_angle_slope: df(&g.contact_angle_difference)?,
        roll_slope: df(&g.roll)?,
        gravitational_stiffness: -df(&g.lateral_force)?,
    })
}

impl GeometryGains {
    /// The linear element's parameters `p` with these geometry numbers.
    pub fn apply(&self, p: &WheelRailParams) -> WheelRailParams {
        WheelRailParams {
            conicity: self.conicity,
            contact_angle_slope: self.contact_angle_slope,
            roll_slope: self.roll_slope,
            gravitational_stiffness: self.gravitational_stiffness,
            ..*p
        }
    }
}

/// One wheel's rigid contact at a displacement: everything the force law needs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelContact {
    /// Rolling radius r \[m\].
    pub rolling_radius: f64,
    /// Contact angle δ \[rad\] (positive: normal force towards the track centre).
    pub contact_angle: f64,
    /// Lateral position of the contact from the wheelset centre e \[m\].
    pub lateral_arm: f64,
    /// Depth of the contact below the axle centre h \[m\].
    pub vertical_arm: f64,
    /// sin δ and cos δ of the contact angle \[-\] (from the table's rows by the angle-addition
    /// formula, `TableRows`, or the libm functions).
    pub sin_cos: (f64, f64),
    /// Relative curvature terms A (rolling direction), B (across) for Hertz \[1/m\]; NaN when the
    /// geometry gives no curvatures or the element needs no Hertz ellipse (no axle load).
    pub curvature: [f64; 2],
    /// Two contacts on this wheel at the nearest table row.
    pub two_point: bool,
}

/// The geometry at one pose: both wheels, the roll slope and the lateral force of the normal
/// loads when it comes from a column.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Pose {
    /// Right wheel, left wheel.
    pub wheels: [WheelContact; 2],
    /// dφ_w/dy at the wheelset's displacement \[rad/m\].
    pub roll_slope: f64,
    /// Lateral force of the normal loads from the element's numbers or the table's column \[N\];
    /// NaN when it follows from the per-wheel statics instead.
    pub lateral_force: f64,
}

/// Largest angle increment |u| \[rad\] that [`sin_cos_from`] takes by its series.
const SERIES_LIMIT: f64 = 0.125;

/// sin and cos of the angle `angle` = a + u \[rad\] from (sin a, cos a) = `row` and the increment
/// `u` \[rad\]: sin(a + u) = sin a + (cos a·sin u − sin a·(1 − cos u)), cos(a + u) =
/// cos a − (sin a·sin u + cos a·(1 − cos u)), with sin u and 1 − cos u by their Taylor series to
/// u⁹ and u¹⁰ (truncation below 3e-18 for |u| ≤ 1/8). u = 0 gives the row's values exactly; a
/// larger increment (a jump to the flange between two rows) takes the libm functions of `angle`.
/// Within a few units in the last place of `angle.sin_cos()` (the rounding of a + u to `angle`
/// included; tested).
#[inline(always)]
pub(crate) fn sin_cos_from(row: (f64, f64), angle: f64, u: f64) -> (f64, f64) {
    if u == 0.0 {
        return row;
    }
    if u.abs() > SERIES_LIMIT {
        return angle.sin_cos();
    }
    let (sa, ca) = row;
    let u2 = u * u;
    let su = u
        * (1.0
            - u2 * (1.0 / 6.0 - u2 * (1.0 / 120.0 - u2 * (1.0 / 5040.0 - u2 * (1.0 / 362_880.0)))));
    let vu = u2
        * (0.5
            - u2 * (1.0 / 24.0
                - u2 * (1.0 / 720.0 - u2 * (1.0 / 40_320.0 - u2 * (1.0 / 3_628_800.0)))));
    (sa + (ca * su - sa * vu), ca - (sa * su + ca * vu))
}

/// A geometry table prepared for the force law when the element is built: one record per segment
/// (between rows k and k+1) with everything an evaluation reads there — both rows' ends, the
/// reciprocal of the segment's width, the roll slope, and the sines and cosines of the contact
/// angles at the segment's first row — so that a position is found by one guess on the table's
/// mean spacing and one comparison, and every column is interpolated from the one record. The
/// interpolated values are those of the columns themselves: f_k + t·(f_{k+1} − f_k) with the
/// differences taken as the table gives them, t = (x − y_k)·(1/(y_{k+1} − y_k)).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TableRows {
    /// The table's rows y \[m\] (for the search when the guess misses).
    y: Vec<f64>,
    /// y of the first row \[m\].
    first: f64,
    /// y of the last row \[m\].
    last: f64,
    /// Segments per metre of the mean spacing, (n − 1)/(y_{n−1} − y_0) \[1/m\].
    guess_scale: f64,
    /// Each segment's ends, 1/width, roll slope and lateral force (the same as in `segments`,
    /// for the search).
    bases: Vec<SegmentBase>,
    /// The segments.
    segments: Segments,
}

#[derive(Debug, Clone, PartialEq)]
enum Segments {
    /// A table without per-wheel columns: both wheels from the difference columns.
    Difference(Vec<DifferenceSegment>),
    /// Per-wheel columns.
    PerWheel {
        /// The segments.
        segments: Vec<PerWheelSegment>,
        /// Whether each wheel's columns give the wheel and rail curvatures (right, left).
        curvatures: [bool; 2],
    },
}

/// What every segment holds: its ends, 1/width and the roll slope.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SegmentBase {
    /// y at the first row and the next \[m\].
    y: [f64; 2],
    /// 1/(y_{k+1} − y_k) \[1/m\].
    inv_width: f64,
    /// The slope of the roll column over the segment \[rad/m\], and at the segment's first row
    /// when it is an interior row (the mean of both segments' slopes) \[rad/m\].
    roll_slope: [f64; 2],
    /// The lateral-force column at the first row and its increment over the segment \[N\].
    lateral_force: [f64; 2],
}

/// A segment of a table without per-wheel columns.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DifferenceSegment {
    base: SegmentBase,
    /// Δr at the first row and its increment \[m\].
    delta_r: [f64; 2],
    /// The right wheel's contact angle ½(δ_R − δ_L) at the first row and its increment \[rad\]
    /// (the left wheel's is its negative).
    angle: [f64; 2],
    /// sin and cos of the right wheel's angle at the first row \[-\].
    sin_cos: (f64, f64),
}

/// One wheel's columns over a segment of a table with per-wheel columns.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WheelSegment {
    /// Rolling radius \[m\], contact angle \[rad\], contact lateral \[m\] and vertical \[m\]
    /// positions, wheel and rail curvatures \[1/m\] (0 when not given): at the first row.
    at: [f64; 6],
    /// Their increments over the segment.
    step: [f64; 6],
    /// sin and cos of the contact angle at the first row \[-\].
    sin_cos: (f64, f64),
    /// Two-point contact at the first row and the next.
    two_point: [bool; 2],
}

/// A segment of a table with per-wheel columns.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PerWheelSegment {
    base: SegmentBase,
    /// Right wheel, left wheel.
    wheels: [WheelSegment; 2],
}

/// The displacement `x` \[m\] beyond the table.
#[cold]
fn beyond_table(x: f64) -> CoreError {
    CoreError::InvalidInput {
        name: "lateral displacement relative to the rail",
        value: x,
        reason: "lies beyond the wheel/rail geometry table [m]",
    }
}

impl TableRows {
    /// The table `g` prepared (its columns checked by the model's validation: y strictly
    /// increasing, at least two rows, equal lengths).
    pub(crate) fn new(g: &ConstraintFunctions) -> TableRows {
        let y = &g.y;
        let n = y.len();
        let pair = |f: &[f64], k: usize| [f[k], f[k + 1] - f[k]];
        let slope = |k: usize| (g.roll[k + 1] - g.roll[k]) / (y[k + 1] - y[k]);
        let base = |k: usize| {
            let s = slope(k);
            SegmentBase {
                y: [y[k], y[k + 1]],
                inv_width: 1.0 / (y[k + 1] - y[k]),
                roll_slope: [s, if k >= 1 { 0.5 * (s + slope(k - 1)) } else { s }],
                lateral_force: pair(&g.lateral_force, k),
            }
        };
        let segments = match (&g.right, &g.left) {
            (Some(wr), Some(wl)) => {
                let wheel = |w: &crate::model::WheelColumns, k: usize| {
                    let col = |f: &[f64], i: usize| if f.is_empty() { 0.0 } else { f[i] };
                    let row = |i: usize| {
                        [
                            w.rolling_radius[i],
                            w.contact_angle[i],
                            w.contact_lateral[i],
                            w.contact_vertical[i],
                            col(&w.wheel_curvature, i),
                            col(&w.rail_curvature, i),
                        ]
                    };
                    let (a, b) = (row(k), row(k + 1));
                    let tp = |i: usize| w.two_point.get(i).copied().unwrap_or(false);
                    WheelSegment {
                        at: a,
                        step: std::array::from_fn(|j| b[j] - a[j]),
                        sin_cos: a[1].sin_cos(),
                        two_point: [tp(k), tp(k + 1)],
                    }
                };
                Segments::PerWheel {
                    segments: (0..n - 1)
                        .map(|k| PerWheelSegment {
                            base: base(k),
                            wheels: [wheel(wr, k), wheel(wl, k)],
                        })
                        .collect(),
                    curvatures: [wr.has_curvatures(), wl.has_curvatures()],
                }
            }
            _ => Segments::Difference(
                (0..n - 1)
                    .map(|k| {
                        let d = &g.contact_angle_difference;
                        let (a, b) = (0.5 * d[k], 0.5 * d[k + 1]);
                        DifferenceSegment {
                            base: base(k),
                            delta_r: pair(&g.delta_r, k),
                            angle: [a, b - a],
                            sin_cos: a.sin_cos(),
                        }
                    })
                    .collect(),
            ),
        };
        TableRows {
            bases: (0..n - 1).map(base).collect(),
            y: y.clone(),
            first: y[0],
            last: y[n - 1],
            guess_scale: (n - 1) as f64 / (y[n - 1] - y[0]),
            segments,
        }
    }

    /// Whether the table has per-wheel columns.
    #[inline(always)]
    pub(crate) fn per_wheel(&self) -> bool {
        matches!(self.segments, Segments::PerWheel { .. })
    }

    /// The segment holding `x` \[m\] (index k: between rows k and k+1; the last segment for the
    /// last row), the same as a bisection of the rows finds; beyond the table an `InvalidInput`
    /// error.
    #[inline(always)]
    pub(crate) fn segment(&self, x: f64) -> Result<usize> {
        if !(x >= self.first && x <= self.last) {
            return Err(beyond_table(x));
        }
        // The guess on a uniform grid (exact for the usual evenly spaced tables); x − y₀ ≥ 0.
        let g = (((x - self.first) * self.guess_scale) as u32 as usize).min(self.bases.len() - 1);
        let b = &self.bases[g];
        if b.y[0] <= x && x < b.y[1] {
            Ok(g)
        } else {
            Ok(self.search(x, g))
        }
    }

    /// [`Self::segment`] when the guess misses: bisection of the rows.
    #[cold]
    #[inline(never)]
    fn search(&self, x: f64, guess: usize) -> usize {
        let y = &self.y;
        let n = y.len();
        let holds = |k: usize| k + 1 < n && y[k] <= x && x < y[k + 1];
        if holds(guess + 1) {
            guess + 1
        } else if guess >= 1 && holds(guess - 1) {
            guess - 1
        } else {
            y.partition_point(|&v| v <= x).clamp(1, n - 1) - 1
        }
    }

    #[inline(always)]
    fn base(&self, k: usize) -> &SegmentBase {
        &self.bases[k]
    }

    /// The fraction t \[-\] of `x` \[m\] along segment `k`.
    #[inline(always)]
    pub(crate) fn fraction(&self, k: usize, x: f64) -> f64 {
        let b = self.base(k);
        (x - b.y[0]) * b.inv_width
    }
}

/// Where the wheels' and the wheelset's positions lie in a table: segment and fraction of each,
/// and whether the three coincide (no gauge input).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Located {
    mid: (usize, f64),
    right: (usize, f64),
    left: (usize, f64),
    same: bool,
}

impl TableRows {
    /// Locate the wheel displacements relative to their rails `y_right`, `y_left` \[m\] and the
    /// wheelset's relative to the track centre `y_mid` \[m\] (once when they coincide).
    ///
    /// # Errors
    /// `InvalidInput` for a position beyond the table.
    #[inline(always)]
    pub(crate) fn locate(&self, y_right: f64, y_left: f64, y_mid: f64) -> Result<Located> {
        let km = self.segment(y_mid)?;
        let mid = (km, self.fraction(km, y_mid));
        let same = y_right.to_bits() == y_mid.to_bits() && y_left.to_bits() == y_mid.to_bits();
        if same {
            return Ok(Located {
                mid,
                right: mid,
                left: mid,
                same,
            });
        }
        let (kr, kl) = (self.segment(y_right)?, self.segment(y_left)?);
        Ok(Located {
            mid,
            right: (kr, self.fraction(kr, y_right)),
            left: (kl, self.fraction(kl, y_left)),
            same,
        })
    }
}

/// Evaluate the geometry: wheel displacements relative to their rails `y_right`, `y_left` \[m\],
/// the wheelset's displacement relative to the track centre `y_mid` \[m\]; `table` is the
/// element's prepared table ([`TableRows::new`]) with the positions located in it
/// ([`TableRows::locate`]). Curvatures are filled only with `statics` (an axle load, the only
/// case a Hertz ellipse is made from them).
#[inline(always)]
pub(crate) fn pose(
    p: &WheelRailParams,
    table: Option<(&TableRows, &Located)>,
    statics: bool,
    y_right: f64,
    y_left: f64,
    y_mid: f64,
) -> Pose {
    let (r0, l) = (p.rolling_radius, p.contact_half_spacing);
    let nan2 = [f64::NAN; 2];
    let Some(table) = table else {
        // A cone of conicity λ on knife-edge rails at ±l (the linear element's numbers).
        let wheel = |s: f64, yw: f64| {
            let contact_angle = 0.5 * p.contact_angle_slope * yw * s;
            WheelContact {
                rolling_radius: r0 + s * p.conicity * yw,
                contact_angle,
                sin_cos: contact_angle.sin_cos(),
                lateral_arm: s * l,
                vertical_arm: r0 + s * p.conicity * yw,
                curvature: nan2,
                two_point: false,
            }
        };
        return Pose {
            wheels: [wheel(1.0, y_right), wheel(-1.0, y_left)],
            roll_slope: p.roll_slope,
            lateral_force: -p.gravitational_stiffness * y_mid,
        };
    };
    let (table, at) = table;
    let ((km, tm), (kr, tr), (kl, tl), same) = (at.mid, at.right, at.left, at.same);
    // The slope at an interior row is the mean of both segments'.
    let mb = table.base(km);
    let roll_slope = mb.roll_slope[usize::from(tm == 0.0)];
    let lateral = |b: &SegmentBase, t: f64| b.lateral_force[0] + t * b.lateral_force[1];
    match &table.segments {
        Segments::Difference(segments) => {
            let (right, left, lateral_force) = if same {
                let (right, left) = difference_wheels(r0, l, &segments[km], tm);
                (right, left, lateral(mb, tm))
            } else {
                let (sr, sl) = (&segments[kr], &segments[kl]);
                (
                    difference_wheels(r0, l, sr, tr).0,
                    difference_wheels(r0, l, sl, tl).1,
                    0.5 * (lateral(&sr.base, tr) + lateral(&sl.base, tl)),
                )
            };
            Pose {
                wheels: [right, left],
                roll_slope,
                lateral_force,
            }
        }
        Segments::PerWheel {
            segments,
            curvatures,
        } => {
            let (sr, sl) = (&segments[kr], &segments[kl]);
            let wheels = [
                per_wheel(&sr.wheels[0], tr, statics && curvatures[0]),
                per_wheel(&sl.wheels[1], tl, statics && curvatures[1]),
            ];
            // Each wheel carries half of the (odd) lateral force of its own offset.
            let lateral_force = if statics {
                f64::NAN
            } else {
                0.5 * (lateral(&sr.base, tr) + lateral(&sl.base, tl))
            };
            Pose {
                wheels,
                roll_slope,
                lateral_force,
            }
        }
    }
}

/// Both wheels at fraction `t` of segment `seg` of a table without per-wheel columns: the
/// rolling radii r₀ ± Δr/2 (nominal radius `r0` \[m\]), the contact angles ±½(δ_R − δ_L), the
/// arms ±l (`l` \[m\]) and the depths r. The left wheel's angle, increment and row sine are the
/// right wheel's negated exactly, so its sine is the right one's negated and its cosine the same.
#[inline(always)]
fn difference_wheels(
    r0: f64,
    l: f64,
    seg: &DifferenceSegment,
    t: f64,
) -> (WheelContact, WheelContact) {
    let half = 0.5 * (seg.delta_r[0] + t * seg.delta_r[1]);
    let u = t * seg.angle[1];
    let delta = seg.angle[0] + u;
    let (sd, cd) = sin_cos_from(seg.sin_cos, delta, u);
    let wheel = |r: f64, s: f64| WheelContact {
        rolling_radius: r,
        contact_angle: s * delta,
        sin_cos: (s * sd, cd),
        lateral_arm: s * l,
        vertical_arm: r,
        curvature: [f64::NAN; 2],
        two_point: false,
    };
    (wheel(r0 + half, 1.0), wheel(r0 - half, -1.0))
}

/// A wheel at fraction `t` of its columns over a segment `w`; curvatures with `curvatures`.
#[inline(always)]
fn per_wheel(w: &WheelSegment, t: f64, curvatures: bool) -> WheelContact {
    let v: [f64; 6] = std::array::from_fn(|j| w.at[j] + t * w.step[j]);
    let u = t * w.step[1];
    let delta = w.at[1] + u;
    let sc = sin_cos_from(w.sin_cos, delta, u);
    let curvature = if curvatures {
        [0.5 * sc.1 / v[0], 0.5 * (v[4] + v[5])]
    } else {
        [f64::NAN; 2]
    };
    WheelContact {
        rolling_radius: v[0],
        contact_angle: delta,
        sin_cos: sc,
        lateral_arm: v[2],
        vertical_arm: v[3],
        curvature,
        two_point: w.two_point[usize::from(t >= 0.5)],
    }
}

/// Normal forces (N_R, N_L) \[N\] of the rigid frictionless wheelset under the axle load `w` \[N\]:
/// vertical balance and moment about the axle centre, as the geometry module's table statics.
pub(crate) fn normal_forces(w: f64, right: &WheelContact, left: &WheelContact) -> (f64, f64) {
    let (sl, cl) = left.sin_cos;
    let (sr, cr) = right.sin_cos;
    let (ply, plz) = (left.lateral_arm, left.vertical_arm);
    let (pry, prz) = (right.lateral_arm, right.vertical_arm);
    let (a11, a12) = (cl, cr);
    let (a21, a22) = (-ply * cl - plz * sl, -pry * cr + prz * sr);
    let det = a11 * a22 - a12 * a21;
    (-a21 / det * w, a22 / det * w)
}
