//! The rigid contact search of [`Geometry`]: the gap of one wheel over its rail, the basins and
//! windows of the minimum, the roll root and the contact of one side.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop,
    clippy::float_cmp
)]

use super::*;

/// Candidate minima whose coarse gap is within this of the smallest are searched during the
/// roll iteration \[m\].
pub(super) const WINDOW_MARGIN: f64 = 2e-5;

/// Largest error of a coarse-scan gap against the refined minimum of its basin that the search
/// allows for when choosing basins to refine \[m\] (≈ ½·κ·(stride·step)² for relative curvatures
/// up to 150 1/m).
pub(super) const COARSE_ERROR: f64 = 5e-5;

/// The roll iteration stops when the two wheels' gaps agree to this \[m\] (1e-13 m).
pub(super) const ROLL_TOLERANCE: f64 = 1e-13;

/// Walk from node `start` downhill on the gap to a local minimum of the nodal gaps: returns the node,
/// its gap and the gaps of its two neighbours (INF beyond the ends).
pub(super) fn descend(
    gap: &dyn Fn(usize) -> f64,
    start: usize,
    n: usize,
) -> (usize, f64, f64, f64) {
    let at = |i: isize| {
        if i < 0 || i as usize >= n {
            f64::INFINITY
        } else {
            gap(i as usize)
        }
    };
    let mut j = start as isize;
    let mut g = at(j);
    let mut gm = at(j - 1);
    let mut gp = at(j + 1);
    if gm < g {
        while gm < g {
            j -= 1;
            gp = g;
            g = gm;
            gm = at(j - 1);
        }
    } else {
        while gp < g {
            j += 1;
            gm = g;
            g = gp;
            gp = at(j + 1);
        }
    }
    (j as usize, g, gm, gp)
}

pub(super) fn no_overlap(y: f64, roll: f64) -> ContactError {
    ContactError::ContactNotFound(format!(
        "no wheel/rail overlap at y = {y} m, roll = {roll} rad: the wheels have left the rails"
    ))
}

pub(super) fn check_positive(name: &'static str, v: f64) -> Result<f64> {
    crate::error::positive(name, v)
}

impl Geometry {
    #[inline]
    pub(super) fn trig(&self, roll: f64) -> Trig {
        let (syaw, cyaw) = self.yaw_sin_cos;
        if self.opts.classical_kinematics {
            Trig {
                c_lat: 1.0,
                s_lat: 0.0,
                s_vert: roll,
                c_vert: 1.0,
                syaw,
                cyaw,
            }
        } else {
            let (sn, cs) = roll.sin_cos();
            Trig {
                c_lat: cs,
                s_lat: sn,
                s_vert: sn,
                c_vert: cs,
                syaw,
                cyaw,
            }
        }
    }

    /// A wheel circle (lateral arm `arm` = b + y_w, radius `zarm`) of side `s` at lateral
    /// displacement y (z_c = 0): the point of the circle with the smallest vertical gap to the
    /// rail, at angle θ ahead of the lowest point. Returns (rail-frame y, gap, θ) or None off the
    /// rail. Without yaw θ = 0; with yaw θ solves dg/dθ = 0, i.e.
    /// tan θ = −σ z_r′ sin ψ / (c_vert + σ z_r′ s_lat cos ψ) (fixed-point iteration).
    #[inline]
    pub(super) fn circle_gap(
        &self,
        s: &Side,
        y: f64,
        t: &Trig,
        arm: f64,
        zarm: f64,
    ) -> Option<(f64, f64, f64)> {
        let q = s.sign * y - s.a;
        if self.yaw == 0.0 {
            let yr = q + arm * t.c_lat - zarm * s.sign * t.s_lat;
            let zt = arm * s.sign * t.s_vert + zarm * t.c_vert;
            return s.rail.eval_z(yr).map(|zr| (yr, zr - zt, 0.0));
        }
        let mut theta = 0.0f64;
        let mut out = None;
        for _ in 0..4 {
            let (st, ct) = theta.sin_cos();
            let zd = zarm * ct;
            let x = zarm * st;
            let ylat = arm * t.c_lat - s.sign * zd * t.s_lat;
            let yr = q + s.sign * x * t.syaw + ylat * t.cyaw;
            let zt = arm * s.sign * t.s_vert + zd * t.c_vert;
            let (zr, dz) = s.rail.eval(yr)?;
            out = Some((yr, zr - zt, theta));
            let next = (-s.sign * dz * t.syaw).atan2(t.c_vert + s.sign * dz * t.s_lat * t.cyaw);
            if (next - theta).abs() < 1e-13 {
                break;
            }
            theta = next;
        }
        out
    }

    /// Vertical gap between wheel and rail at every wheel-profile grid node for a solved state
    /// (`right` selects the wheel): (wheel-profile y \[m\], gap \[m\], rail-profile y in the
    /// track-aligned rail frame \[m\]); gap = +inf where the wheel is not over the rail.
    pub fn gap_profile(&self, state: &ContactState, right: bool) -> Vec<(f64, f64, f64)> {
        let s = if right { &self.right } else { &self.left };
        let t = self.trig(state.roll);
        (0..s.wheel.z.len())
            .map(|i| {
                let yw = s.wheel.node(i);
                let (arm, zarm) = s.arms[i];
                match self.circle_gap(s, state.y, &t, arm, zarm) {
                    Some((yr, g, _)) => (yw, g - state.z_axle, yr),
                    None => (yw, f64::INFINITY, f64::NAN),
                }
            })
            .collect()
    }

    /// Axle height at y = 0 \[m\] (reference of the rise).
    pub fn z_reference(&self) -> f64 {
        self.z0
    }

    /// Minimum vertical gap of one side for a pose (z_c = 0): (gap, wheel y, second-min gap and y).
    /// Wheel node range that can lie over the rail at this pose (with a margin of one stride).
    pub(super) fn scan_range(&self, s: &Side, y: f64, roll: f64, stride: usize) -> (usize, usize) {
        let w = &s.wheel;
        let n = w.z.len();
        let (ra, rb) = s.rail.range();
        let (zlo, zhi) = s.wheel_z_range;
        let t = self.trig(roll);
        let r0 = self.track.nominal_radius;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for yr in [ra, rb] {
            for zb in [r0 + zlo, r0 + zhi] {
                let yw = ((yr + s.a - s.sign * y) / t.cyaw + s.sign * zb * t.s_lat) / t.c_lat - s.b;
                lo = lo.min(yw);
                hi = hi.max(yw);
            }
        }
        let i0 = ((lo - w.y0) / w.step).floor() - stride as f64;
        let i1 = ((hi - w.y0) / w.step).ceil() + stride as f64;
        if !(i0.is_finite() && i1.is_finite()) {
            return (0, n - 1);
        }
        let i0 = i0.clamp(0.0, (n - 1) as f64) as usize;
        let i1 = i1.clamp(0.0, (n - 1) as f64) as usize;
        (i0, i1.max(i0))
    }

    pub(super) fn side_gap(&self, s: &Side, y: f64, roll: f64) -> Option<(f64, f64, f64, f64)> {
        self.side_gap_windows(s, y, roll).map(|v| v.0)
    }

    /// Full search of one side: (gap, wheel y, second gap, second wheel y) and the candidate
    /// windows for the next iteration or position.
    #[allow(clippy::type_complexity)]
    pub(super) fn side_gap_windows(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
    ) -> Option<((f64, f64, f64, f64), Vec<(usize, usize)>)> {
        let t = self.trig(roll);
        if self.yaw != 0.0 {
            let gap_at = |i: usize| -> f64 {
                let (arm, zarm) = s.arms[i];
                self.circle_gap(s, y, &t, arm, zarm)
                    .map_or(f64::INFINITY, |v| v.1)
            };
            return self.side_gap_search(s, y, roll, gap_at);
        }
        // y_r = σ·y_t − a = (σy − a) + A·c_lat − σ·Z·s_lat, z_t = σ·A·s_vert + Z·c_vert (no yaw)
        let q = s.sign * y - s.a;
        let (cl, ssl, ssv, cv) = (t.c_lat, s.sign * t.s_lat, s.sign * t.s_vert, t.c_vert);
        let gap_at = |i: usize| -> f64 {
            let (arm, zarm) = s.arms[i];
            let yr = q + arm * cl - zarm * ssl;
            let zt = arm * ssv + zarm * cv;
            match s.rail.eval_z(yr) {
                Some(zr) => zr - zt,
                None => f64::INFINITY,
            }
        };
        self.side_gap_search(s, y, roll, gap_at)
    }

    /// The body of [`Geometry::side_gap_windows`] for a nodal gap function.
    #[allow(clippy::type_complexity)]
    pub(super) fn side_gap_search<F: Fn(usize) -> f64>(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        gap_at: F,
    ) -> Option<((f64, f64, f64, f64), Vec<(usize, usize)>)> {
        let w = &s.wheel;
        let n = w.z.len();
        let stride = self.opts.coarse_stride.min(n / 4).max(1);
        // coarse scan with local minima, over the part of the wheel that can touch the rail
        let (i0, i1) = self.scan_range(s, y, roll, stride);
        let mut coarse: Vec<(f64, usize)> = Vec::with_capacity((i1 - i0) / stride + 2);
        let mut i = i0;
        while i <= i1 {
            coarse.push((gap_at(i), i));
            i += stride;
        }
        let mut best = 0;
        for k in 1..coarse.len() {
            if coarse[k].0 < coarse[best].0 {
                best = k;
            }
        }
        if !coarse[best].0.is_finite() {
            return None;
        }
        let refine = |k: usize| -> (f64, f64) {
            let (bj, bg, gm, gp) = descend(&gap_at, coarse[k].1, n);
            if bj > 0 && bj + 1 < n {
                let den = gm - 2.0 * bg + gp;
                if gm.is_finite() && gp.is_finite() && den > 0.0 {
                    let t = (0.5 * (gm - gp) / den).clamp(-0.5, 0.5);
                    let yw = w.node(bj) + t * w.step;
                    let gv = self.gap_continuous(s, y, roll, yw);
                    if gv.is_finite() && gv <= bg {
                        return (gv, yw);
                    }
                }
            }
            (bg, w.node(bj))
        };
        // refine every basin whose coarse gap is within the coarse sampling error of the best
        // one: the lowest refined minimum is the contact, the lowest one far enough from it a
        // second contact candidate
        let is_local_min = |k: usize| {
            (k == 0 || coarse[k].0 <= coarse[k - 1].0)
                && (k + 1 == coarse.len() || coarse[k].0 <= coarse[k + 1].0)
                && coarse[k].0.is_finite()
        };
        let lim = coarse[best].0 + self.opts.two_point_tolerance + COARSE_ERROR;
        let mut refined: Vec<(f64, f64)> = Vec::with_capacity(4);
        for k in 0..coarse.len() {
            if k == best || (is_local_min(k) && coarse[k].0 < lim) {
                refined.push(refine(k));
            }
        }
        let (g1, y1) =
            refined.iter().copied().fold(
                (f64::INFINITY, f64::NAN),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        let second = refined
            .iter()
            .copied()
            .filter(|r| (r.1 - y1).abs() >= self.opts.two_point_separation)
            .fold(
                (f64::INFINITY, f64::NAN),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        let mut wins = Vec::new();
        let j = (((y1 - w.y0) / w.step).round().max(0.0) as usize).min(n - 1);
        let half = (stride / 2).max(2);
        wins.push((j.saturating_sub(half), (j + half).min(n - 1)));
        for k in 0..coarse.len() {
            if k != best && is_local_min(k) && coarse[k].0 <= coarse[best].0 + WINDOW_MARGIN {
                let c = coarse[k].1;
                wins.push((c.saturating_sub(stride), (c + stride).min(n - 1)));
            }
        }
        Some(((g1, y1, second.0, second.1), wins))
    }

    pub(super) fn gap_continuous(&self, s: &Side, y: f64, roll: f64, yw: f64) -> f64 {
        let Some((zw, _)) = s.wheel.eval(yw) else {
            return f64::INFINITY;
        };
        let t = self.trig(roll);
        self.circle_gap(s, y, &t, s.b + yw, self.track.nominal_radius + zw)
            .map_or(f64::INFINITY, |v| v.1)
    }

    pub(super) fn balance(&self, y: f64, roll: f64) -> Result<f64> {
        let l = self.side_gap(&self.left, y, roll);
        let r = self.side_gap(&self.right, y, roll);
        match (l, r) {
            (Some(l), Some(r)) => Ok(r.0 - l.0),
            _ => Err(no_overlap(y, roll)),
        }
    }

    /// Fine-node windows around every coarse local minimum whose gap is within
    /// [`WINDOW_MARGIN`] of the smallest: where the minimum can be while the roll changes by the
    /// small amounts of one position's iteration (verified by a full search afterwards).
    pub(super) fn windows(&self, s: &Side, y: f64, roll: f64) -> Option<Vec<(usize, usize)>> {
        self.side_gap_windows(s, y, roll).map(|v| v.1)
    }

    /// Minimum gap over the windows (fine scan, then a parabolic refinement).
    pub(super) fn window_gap(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        wins: &[(usize, usize)],
    ) -> Option<(f64, f64)> {
        let t = self.trig(roll);
        if self.yaw != 0.0 {
            let gap = |i: usize| -> f64 {
                let (arm, zarm) = s.arms[i];
                self.circle_gap(s, y, &t, arm, zarm)
                    .map_or(f64::INFINITY, |v| v.1)
            };
            return self.window_search(s, y, roll, wins, gap);
        }
        let q = s.sign * y - s.a;
        let (cl, ssl, ssv, cv) = (t.c_lat, s.sign * t.s_lat, s.sign * t.s_vert, t.c_vert);
        let gap = |i: usize| {
            let (arm, zarm) = s.arms[i];
            let yr = q + arm * cl - zarm * ssl;
            let zt = arm * ssv + zarm * cv;
            match s.rail.eval_z(yr) {
                Some(zr) => zr - zt,
                None => f64::INFINITY,
            }
        };
        self.window_search(s, y, roll, wins, gap)
    }

    /// The body of [`Geometry::window_gap`] for a nodal gap function.
    pub(super) fn window_search<F: Fn(usize) -> f64>(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        wins: &[(usize, usize)],
        gap: F,
    ) -> Option<(f64, f64)> {
        let w = &s.wheel;
        let n = w.z.len();
        let (mut bg, mut bj, mut bm, mut bp) =
            (f64::INFINITY, usize::MAX, f64::INFINITY, f64::INFINITY);
        for &(lo, hi) in wins {
            let (j, g, gm, gp) = descend(&gap, (lo + hi) / 2, n);
            if g < bg {
                (bg, bj, bm, bp) = (g, j, gm, gp);
            }
        }
        if bj == usize::MAX || !bg.is_finite() {
            return None;
        }
        if bj > 0 && bj + 1 < n {
            let (gm, gp) = (bm, bp);
            let den = gm - 2.0 * bg + gp;
            if gm.is_finite() && gp.is_finite() && den > 0.0 {
                let t = (0.5 * (gm - gp) / den).clamp(-0.5, 0.5);
                let yw = w.node(bj) + t * w.step;
                let gv = self.gap_continuous(s, y, roll, yw);
                if gv.is_finite() && gv <= bg {
                    return Some((gv, yw));
                }
            }
        }
        Some((bg, w.node(bj)))
    }

    /// Root of the roll balance F(φ) = g_R − g_L from `guess`: bracket by secant steps, then
    /// Illinois regula falsi.
    pub(super) fn roll_root(&self, f: &dyn Fn(f64) -> Result<f64>, guess: f64) -> Result<f64> {
        let slope_guess = -(self.left.b + self.right.b); // dF/dφ ≈ −(sum of the lateral arms)
        let mut a = guess;
        let mut fa = f(a)?;
        let fa0 = fa;
        if fa == 0.0 {
            return Ok(a);
        }
        let mut b = a - fa / slope_guess;
        if b == a {
            b = a + 1e-12;
        }
        let mut fb = f(b)?;
        if fb.abs() < ROLL_TOLERANCE {
            return Ok(b);
        }
        if fa * fb > 0.0 {
            // expand geometrically from the guess, first in the direction of the linear model
            // (secant extrapolation can run away where F is not monotone, at contact jumps), then
            // in the other; a pose where the wheels leave the rails ends that direction
            let h0 = (b - a).abs().max(1e-9);
            let dir0 = (b - a).signum();
            let mut found = None;
            'dirs: for dir in [dir0, -dir0] {
                let (mut pa, mut pfa) = (guess, fa0);
                let mut h = h0;
                while h <= 0.05 {
                    let c = guess + dir * h;
                    let fc = match f(c) {
                        Ok(v) => v,
                        Err(_) => break,
                    };
                    if fc.abs() < ROLL_TOLERANCE {
                        return Ok(c);
                    }
                    if fc * pfa < 0.0 {
                        found = Some((pa, pfa, c, fc));
                        break 'dirs;
                    }
                    pa = c;
                    pfa = fc;
                    h *= 2.0;
                }
            }
            match found {
                Some((pa, pfa, c, fc)) => {
                    a = pa;
                    fa = pfa;
                    b = c;
                    fb = fc;
                }
                None => {
                    return Err(ContactError::Convergence {
                        what: "wheelset roll bracket (no balance within ±0.05 rad of the guess)",
                        iterations: 2 * 26,
                        residual: fb.abs(),
                    })
                }
            }
        }
        for _ in 0..100 {
            if fb.abs() < ROLL_TOLERANCE || (b - a).abs() < 1e-14 {
                return Ok(b);
            }
            let c = b - fb * (b - a) / (fb - fa);
            let fc = f(c)?;
            if fc * fb < 0.0 {
                a = b;
                fa = fb;
            } else {
                fa *= 0.5;
            }
            b = c;
            fb = fc;
        }
        Ok(b)
    }

    /// The rigid contacts at lateral displacement `y` \[m\] with the roll prescribed \[rad\] (no roll
    /// balance): each wheel's contact is its own minimum vertical gap at that pose; `z_axle` is the
    /// mean of the two wheels' touching heights (they differ by the roll imbalance). For comparing
    /// contact positions at another tool's roll.
    pub fn solve_at_roll(&self, y: f64, roll: f64) -> Result<ContactState> {
        crate::error::finite("y", y)?;
        crate::error::finite("roll", roll)?;
        let l = self.side_gap(&self.left, y, roll);
        let r = self.side_gap(&self.right, y, roll);
        let (Some(sl), Some(sr)) = (l, r) else {
            return Err(no_overlap(y, roll));
        };
        let z_axle = 0.5 * (sl.0 + sr.0);
        Ok(ContactState {
            y,
            roll,
            z_axle,
            left: self.side_contact(&self.left, y, roll, z_axle, sl),
            right: self.side_contact(&self.right, y, roll, z_axle, sr),
        })
    }

    /// Solve the rigid contact at lateral displacement `y` \[m\], starting the roll iteration at
    /// `roll_guess` \[rad\].
    pub fn solve(&self, y: f64, roll_guess: f64) -> Result<ContactState> {
        self.solve_hinted(y, roll_guess, None).map(|v| v.0)
    }

    #[allow(clippy::type_complexity)]
    pub(super) fn solve_hinted(
        &self,
        y: f64,
        roll_guess: f64,
        hint: Option<&Hint>,
    ) -> Result<(ContactState, Hint)> {
        crate::error::finite("y", y)?;
        let guess = if roll_guess.is_finite() {
            roll_guess.clamp(-0.3, 0.3)
        } else {
            0.0
        };
        // fast path: iterate on windows around the candidate minima (from the previous position
        // when given), then verify with full searches
        let (wl, wr) = match hint {
            Some(h) if !h.0.is_empty() && !h.1.is_empty() => (h.0.clone(), h.1.clone()),
            _ => (
                self.windows(&self.left, y, guess)
                    .ok_or_else(|| no_overlap(y, guess))?,
                self.windows(&self.right, y, guess)
                    .ok_or_else(|| no_overlap(y, guess))?,
            ),
        };
        // the last windowed evaluation (roll, left gap, right gap), to verify against full searches
        let last = std::cell::Cell::new((f64::NAN, f64::NAN, f64::NAN));
        let fast = |phi: f64| -> Result<f64> {
            match (
                self.window_gap(&self.left, y, phi, &wl),
                self.window_gap(&self.right, y, phi, &wr),
            ) {
                (Some(l), Some(r)) => {
                    last.set((phi, l.0, r.0));
                    Ok(r.0 - l.0)
                }
                _ => Err(no_overlap(y, phi)),
            }
        };
        let mut roll = match self.roll_root(&fast, guess) {
            Ok(r) => r,
            Err(_) => self.roll_root(&|phi| self.balance(y, phi), guess)?,
        };
        let full = |roll: f64| match (
            self.side_gap_windows(&self.left, y, roll),
            self.side_gap_windows(&self.right, y, roll),
        ) {
            (Some(l), Some(r)) => Ok((l, r)),
            _ => Err(no_overlap(y, roll)),
        };
        let ((mut sl, mut nwl), (mut sr, mut nwr)) = full(roll)?;
        let consistent = |roll: f64, sl: &(f64, f64, f64, f64), sr: &(f64, f64, f64, f64)| {
            let (phi, l, r) = if last.get().0 == roll {
                last.get()
            } else {
                match (
                    self.window_gap(&self.left, y, roll, &wl),
                    self.window_gap(&self.right, y, roll, &wr),
                ) {
                    (Some(l), Some(r)) => (roll, l.0, r.0),
                    _ => return false,
                }
            };
            phi == roll && (l - sl.0).abs() < 1e-12 && (r - sr.0).abs() < 1e-12
        };
        if !consistent(roll, &sl, &sr) {
            roll = self.roll_root(&|phi| self.balance(y, phi), roll)?;
            ((sl, nwl), (sr, nwr)) = full(roll)?;
        }
        let z_axle = 0.5 * (sl.0 + sr.0);
        let state = ContactState {
            y,
            roll,
            z_axle,
            left: self.side_contact(&self.left, y, roll, z_axle, sl),
            right: self.side_contact(&self.right, y, roll, z_axle, sr),
        };
        Ok((state, (nwl, nwr)))
    }

    pub(super) fn side_contact(
        &self,
        s: &Side,
        y: f64,
        roll: f64,
        zc: f64,
        g: (f64, f64, f64, f64),
    ) -> SideContact {
        let t = self.trig(roll);
        let r0 = self.track.nominal_radius;
        let yw = g.1;
        let (zw, _) = s.wheel.eval(yw).unwrap_or((f64::NAN, f64::NAN));
        let zbig = r0 + zw;
        let (yr, theta) = self
            .circle_gap(s, y, &t, s.b + yw, zbig)
            .map_or((f64::NAN, 0.0), |v| (v.0, v.2));
        let yt = s.sign * (yr + s.a);
        let (zr, dzr) = s.rail.eval(yr).unwrap_or((f64::NAN, f64::NAN));
        let _ = zc;
        // longitudinal position: x = R sin θ on the wheel, rotated by the yaw into the track
        let wheel_x = zbig * theta.sin();
        let ylat = s.sign * (s.b + yw) * t.c_lat - zbig * theta.cos() * t.s_lat;
        let track_x = wheel_x * t.cyaw - ylat * t.syaw;
        // back to the rail's own coordinates (undo the cant rotation)
        let (rs, rc) = (-s.rail_rot).sin_cos();
        let own_y = yr * rc - zr * rs;
        let own_z = yr * rs + zr * rc;
        let angle = (-dzr).atan();
        let radius = r0 + zw;
        let two = g.2.is_finite() && g.2 - g.0 <= self.opts.two_point_tolerance;
        SideContact {
            wheel_y: yw,
            wheel_z: zw,
            rail_y: own_y,
            rail_z: own_z,
            rail_height: zr,
            track_y: yt,
            radius,
            angle,
            wheel_curvature_lateral: s.wheel.curvature(yw),
            wheel_curvature_rolling: angle.cos() / radius,
            rail_curvature_lateral: s.rail.curvature(yr),
            n_contacts: if two { 2 } else { 1 },
            second_wheel_y: if two { g.3 } else { f64::NAN },
            wheel_x,
            track_x,
        }
    }
}
