//! Constraint tables: the contact states over a grid of lateral displacements and the
//! constraint functions derived from them.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop,
    clippy::float_cmp
)]

use super::*;

impl Geometry {
    /// The constraint table at the lateral displacements `ys` \[m\] (any order; solved in the given
    /// order with the previous roll as the starting guess).
    pub fn table(&self, ys: &[f64]) -> Result<ConstraintTable> {
        check_rows(ys.len())?;
        let mut rows = Vec::with_capacity(ys.len());
        let mut guess = 0.0;
        let mut hint = None;
        for &y in ys {
            crate::cancel::check(rows.len())?;
            let (st, h) = self.solve_hinted(y, guess, hint.as_ref())?;
            guess = st.roll;
            hint = Some(h);
            rows.push(st);
        }
        Ok(ConstraintTable::from_states(
            rows,
            self.z0,
            self.track.nominal_radius,
            self.opts.jump_threshold,
        ))
    }

    /// The table on a uniform grid y_min, y_min + step, …, ≤ y_max \[m\].
    pub fn table_range(&self, y_min: f64, y_max: f64, step: f64) -> Result<ConstraintTable> {
        let ys = grid(y_min, y_max, step)?;
        // solve outwards from the position nearest 0 so that the roll guesses stay close
        let k0 = ys
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|v| v.0)
            .unwrap_or(0);
        let mut rows = vec![ContactState::default(); ys.len()];
        // roll guesses extrapolated linearly from the two previous positions
        let extrapolate = |rows: &[ContactState],
                           k: usize,
                           prev: Option<usize>,
                           prev2: Option<usize>| match (prev, prev2) {
            (Some(p), Some(q)) if (rows[p].y - rows[q].y).abs() > 0.0 => {
                rows[p].roll
                    + (ys[k] - rows[p].y) * (rows[p].roll - rows[q].roll) / (rows[p].y - rows[q].y)
            }
            (Some(p), _) => rows[p].roll,
            _ => 0.0,
        };
        for k in k0..ys.len() {
            let g = extrapolate(
                &rows,
                k,
                k.checked_sub(1).filter(|&p| p >= k0),
                k.checked_sub(2).filter(|&p| p >= k0),
            );
            crate::cancel::check(k - k0)?;
            rows[k] = self.solve(ys[k], g)?;
        }
        for k in (0..k0).rev() {
            crate::cancel::check(ys.len() - k0 + (k0 - 1 - k))?;
            let p = k + 1;
            let q = if k + 2 < ys.len() && k + 2 <= k0 + 1 {
                Some(k + 2)
            } else {
                None
            };
            let g = extrapolate(&rows, k, Some(p), q);
            rows[k] = self.solve(ys[k], g)?;
        }
        Ok(ConstraintTable::from_states(
            rows,
            self.z0,
            self.track.nominal_radius,
            self.opts.jump_threshold,
        ))
    }
}

/// Largest number of rows of one constraint table (each row is a full contact search, about
/// 0.2 ms, and about 300 bytes of results).
pub const MAX_TABLE_ROWS: usize = 1_000_000;

/// Refuse a table of more than [`MAX_TABLE_ROWS`] rows.
fn check_rows(n: usize) -> Result<()> {
    if n > MAX_TABLE_ROWS {
        return Err(ContactError::InvalidInput {
            name: "number of table rows",
            value: n as f64,
            reason: "more than the 10^6 rows a constraint table may have",
        });
    }
    Ok(())
}

/// Number of points of the uniform grid `lo`, `lo + step`, … ≤ `hi`, computed in floating point
/// so that a step far below the range's resolution cannot overflow; refused above
/// [`MAX_TABLE_ROWS`] with the count it would need, and when the step is below the resolution
/// of the numbers (the points would not advance).
pub fn grid_len(lo: f64, hi: f64, step: f64) -> Result<usize> {
    crate::error::finite("y_min", lo)?;
    crate::error::finite("y_max", hi)?;
    check_positive("y_step", step)?;
    if hi < lo {
        return Err(ContactError::InvalidInput {
            name: "y_max",
            value: hi,
            reason: "must be >= y_min",
        });
    }
    let n = ((hi - lo) / step + 1e-9).floor() + 1.0;
    if !(n <= MAX_TABLE_ROWS as f64) {
        return Err(ContactError::InvalidInput {
            name: "y_step",
            value: step,
            reason: "gives more than 10^6 table rows ((y_max - y_min)/y_step + 1 > 10^6)",
        });
    }
    let resolution = 4.0 * f64::EPSILON * lo.abs().max(hi.abs());
    if n > 1.0 && step <= resolution {
        return Err(ContactError::InvalidInput {
            name: "y_step",
            value: step,
            reason: "is below the floating-point resolution of the displacements",
        });
    }
    Ok(n as usize)
}

/// Uniform grid from `lo` to `hi` \[m\] with `step` \[m\] (checked; at most [`MAX_TABLE_ROWS`]
/// points, see [`grid_len`]).
pub fn grid(lo: f64, hi: f64, step: f64) -> Result<Vec<f64>> {
    let n = grid_len(lo, hi, step)?;
    Ok((0..n).map(|i| lo + step * i as f64).collect())
}

/// Constraint functions vs lateral displacement (columns of equal length).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConstraintTable {
    /// The solved states.
    pub states: Vec<ContactState>,
    /// Lateral displacement y \[m\].
    pub y: Vec<f64>,
    /// Roll φ \[rad\].
    pub roll: Vec<f64>,
    /// Vertical rise of the axle over its centred position (positive up) \[m\].
    pub rise: Vec<f64>,
    /// Rolling-radius difference Δr = r_R − r_L \[m\].
    pub delta_r: Vec<f64>,
    /// Contact-angle difference δ_R − δ_L \[rad\].
    pub delta_angle_difference: Vec<f64>,
    /// Local conicity dΔr/dy / 2 \[-\] (central differences).
    pub conicity_local: Vec<f64>,
    /// Secant conicity Δr / (2y) \[-\] (the local value at y = 0).
    pub conicity_secant: Vec<f64>,
    /// Lateral gravitational force of the rails on the wheelset per axle load F_y/W \[-\], from the
    /// statics of the rigid frictionless wheelset (≈ (tan δ_L − tan δ_R)/2; equals −d(rise)/dy).
    pub gravitational_force_per_load: Vec<f64>,
    /// Lateral gravitational stiffness per axle load −d(F_y/W)/dy \[1/m\].
    pub gravitational_stiffness_lateral: Vec<f64>,
    /// Yaw gravitational stiffness per axle load −(e_L tan δ_L + e_R tan δ_R)/2 \[m\], e the
    /// lateral arms of the contacts from the wheelset centre (negative: destabilising).
    pub gravitational_stiffness_yaw: Vec<f64>,
    /// Rows where the left wheel's contact jumps from the previous row.
    pub jump_left: Vec<bool>,
    /// Rows where the right wheel's contact jumps from the previous row.
    pub jump_right: Vec<bool>,
    /// Rolling-line offset: the displacement where Δr = 0 nearest y = 0 \[m\] (NaN if none).
    pub rolling_line_offset: f64,
}

/// Lateral force of the rails on the rigid, frictionless wheelset per axle load, from the statics of
/// the two normal forces, the axle load at the axle centre and a lateral holding force there
/// (force balance in y and z, moment about x) \[-\].
pub(super) fn lateral_force_per_load(s: &ContactState) -> f64 {
    let (sl, cl) = s.left.angle.sin_cos();
    let (sr, cr) = s.right.angle.sin_cos();
    let (ply, plz) = (s.left.track_y - s.y, s.left.rail_height - s.z_axle);
    let (pry, prz) = (s.right.track_y - s.y, s.right.rail_height - s.z_axle);
    // N_L·cL + N_R·cR = 1 ;  N_L·(−ply·cL − plz·sL) + N_R·(−pry·cR + prz·sR) = 0
    let (a11, a12) = (cl, cr);
    let (a21, a22) = (-ply * cl - plz * sl, -pry * cr + prz * sr);
    let det = a11 * a22 - a12 * a21;
    let nl = a22 / det;
    let nr = -a21 / det;
    nl * sl - nr * sr
}

pub(super) fn central_diff(x: &[f64], f: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            if n < 2 {
                return f64::NAN;
            }
            let (a, b) = if i == 0 {
                (0, 1)
            } else if i + 1 == n {
                (n - 2, n - 1)
            } else {
                (i - 1, i + 1)
            };
            (f[b] - f[a]) / (x[b] - x[a])
        })
        .collect()
}

impl ConstraintTable {
    /// Build the derived columns from solved states.
    pub fn from_states(states: Vec<ContactState>, z0: f64, _r0: f64, jump: f64) -> ConstraintTable {
        let y: Vec<f64> = states.iter().map(|s| s.y).collect();
        let roll = states.iter().map(|s| s.roll).collect();
        let rise = states.iter().map(|s| -(s.z_axle - z0)).collect();
        let delta_r: Vec<f64> = states
            .iter()
            .map(|s| s.right.radius - s.left.radius)
            .collect();
        let dd = states
            .iter()
            .map(|s| s.right.angle - s.left.angle)
            .collect();
        let fy: Vec<f64> = states.iter().map(lateral_force_per_load).collect();
        let kl: Vec<f64> = central_diff(&y, &fy).into_iter().map(|v| -v).collect();
        let ky = states
            .iter()
            .map(|s| {
                -0.5 * ((s.left.track_y - s.y).abs() * s.left.angle.tan()
                    + (s.right.track_y - s.y).abs() * s.right.angle.tan())
            })
            .collect();
        let cl: Vec<f64> = central_diff(&y, &delta_r)
            .into_iter()
            .map(|v| 0.5 * v)
            .collect();
        let cs = (0..y.len())
            .map(|i| {
                if y[i].abs() > 1e-12 {
                    delta_r[i] / (2.0 * y[i])
                } else {
                    cl[i]
                }
            })
            .collect();
        let mut jl = vec![false; y.len()];
        let mut jr = vec![false; y.len()];
        for i in 1..y.len() {
            jl[i] = (states[i].left.wheel_y - states[i - 1].left.wheel_y).abs() > jump;
            jr[i] = (states[i].right.wheel_y - states[i - 1].right.wheel_y).abs() > jump;
        }
        let mut rlo = f64::NAN;
        for i in 1..y.len() {
            let (a, b) = (delta_r[i - 1], delta_r[i]);
            if a == 0.0 || a * b < 0.0 {
                let yz = if a == 0.0 {
                    y[i - 1]
                } else {
                    y[i - 1] + (y[i] - y[i - 1]) * a / (a - b)
                };
                if rlo.is_nan() || yz.abs() < rlo.abs() {
                    rlo = yz;
                }
            }
        }
        if let (Some(&last), Some(&yl)) = (delta_r.last(), y.last()) {
            if last == 0.0 && (rlo.is_nan() || yl.abs() < rlo.abs()) {
                rlo = yl;
            }
        }
        ConstraintTable {
            states,
            y,
            roll,
            rise,
            delta_r,
            delta_angle_difference: dd,
            conicity_local: cl,
            conicity_secant: cs,
            gravitational_force_per_load: fy,
            gravitational_stiffness_lateral: kl,
            gravitational_stiffness_yaw: ky,
            jump_left: jl,
            jump_right: jr,
            rolling_line_offset: rlo,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// True when the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }
}
