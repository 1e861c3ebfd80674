//! The sinusoidal-input describing function of the wheel/rail element's creep saturation, for the
//! quasi-linear analysis ([`crate::analysis::quasilinear`]).
//!
//! # What is computed
//!
//! Under the sinusoidal motion of the quasi-linear system the element's coordinates are
//! (y, ψ, ϑ)(t) = Re(q̂ e^{iωt}) with complex amplitudes q̂ from the critical mode shape. Through the
//! *linear* kinematics of the element (those of [`super::wheel_rail_gains`], at the operating
//! point's conicity, roll slope and contact-angle slope) each wheel's creepages are phasors
//!
//! ```text
//!   ξ̂_R,L = ∓(λ ŷ/r₀ + iω (l ψ̂ + r₀ ϑ̂/2)/V),   η̂ = (1 − r₀σ) iω ŷ/V − ψ̂,   φ̂ = iω ψ̂/V − Δ' ŷ/(2r₀)
//! ```
//!
//! and the linear creep force (F_x, F_y) has the phasor a = −(f11 ξ̂, f22 η̂ + f23 φ̂) (a complex
//! 2-vector), the linear spin moment a_z = f23 η̂ − f33 φ̂. The element's own creep law (the
//! law the simulator evaluates, called here, not restated) is evaluated at the creepages
//! Re(ĉ e^{iθ}) at N equally spaced phases θ over one period, with each wheel's centred normal
//! force, coefficients and ellipse; the first harmonic of its force is b = (2/N) Σ F(θ) e^{−iθ}
//! (the trapezoidal rule, spectrally accurate for a smooth periodic integrand). The equivalent
//! gain is the real 2×2 matrix G with G·a = b, i.e.
//!
//! ```text
//!   G = [Re b, Im b] · [Re a, Im a]⁻¹
//! ```
//!
//! computed in the principal axes of the ellipse traced by the linear force (a phase shift of both
//! phasors leaves G unchanged, and there Re a ⊥ Im a). For a law of the form
//! F = s(|F_lin|)·F_lin/|F_lin| (Vermeulen–Johnson, Shen–Hedrick–Elkins without spin) and a
//! single creepage component, G reduces to the scalar describing function of s on that component;
//! on a circle (|F_lin| constant) it is exactly s(|F_lin|)/|F_lin| times the identity. When the
//! ellipse degenerates to a line (the phasors collinear, minor/major axis below
//! [`MINOR_AXIS_FLOOR`]) its minor axis is set to that floor, perpendicular to the line, so that
//! G stays defined and continuous: along the line it is the scalar first-harmonic gain, across it
//! the gain of a small perpendicular motion. The spin moment gets the scalar gain
//! Re(b_z ā_z)/|a_z|² (1 when a_z = 0).
//!
//! The equivalent linear element replaces each wheel's linear creep force F_lin by G·F_lin
//! (and M_z by the scalar gain times M_z) in the element's linear gains:
//! [`wheel_rail_gains_saturated`].
//!
//! # What is approximated
//!
//! * First-harmonic balance: the higher harmonics of the saturated force are dropped, as for every
//!   describing function.
//! * The creepages are those of the linearised kinematics (the tabulated geometry enters through
//!   its own describing functions, not through the creepages), with no static part: the constant
//!   spin ∓δ₀/r₀ of a tread with a contact angle δ₀ ≠ 0, which the linear element also leaves out,
//!   is left out here.
//! * Each wheel's normal force, creep coefficients and ellipse are those of the centred position
//!   (they do not follow the lateral motion, nor the load transfer of a flange contact).
//! * G is a real matrix on the force phasor, so the equivalent force stays a linear function of
//!   the creepages with the linear element's structure (stiffness and damping ∝ 1/V); its
//!   off-diagonal terms couple the longitudinal and lateral creep forces, which the scalar
//!   coefficients f11, f22 cannot.

use super::law::WheelRailLaw;
use super::WheelRailParams;
use crate::analysis::modal::C64;
use crate::error::{CoreError, Result};
use freightdyn_contact::creep::{linear_forces, CreepCoefficients, CreepForces, Creepage};
use std::f64::consts::PI;

/// Phases per period of the describing function's quadrature.
pub const DF_NODES: usize = 2048;

/// Smallest ratio of minor to major semi-axis of the linear force's ellipse \[-\]; below it the
/// phasors count as collinear and the minor axis is set to this ratio (see the module docs).
pub const MINOR_AXIS_FLOOR: f64 = 1e-6;

/// One wheel's equivalent gain of creep saturation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelCreepGain {
    /// G on the linear creep force (F_x, F_y): rows and columns (x, y) \[-\].
    pub force: [[f64; 2]; 2],
    /// Gain on the linear spin moment M_z \[-\].
    pub moment: f64,
}

impl WheelCreepGain {
    /// The linear law's gain.
    pub const IDENTITY: WheelCreepGain = WheelCreepGain {
        force: [[1.0, 0.0], [0.0, 1.0]],
        moment: 1.0,
    };
}

/// The equivalent gains of both wheels of a wheel/rail element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepGains {
    /// Right wheel.
    pub right: WheelCreepGain,
    /// Left wheel.
    pub left: WheelCreepGain,
}

impl CreepGains {
    /// The linear law's gains.
    pub const IDENTITY: CreepGains = CreepGains {
        right: WheelCreepGain::IDENTITY,
        left: WheelCreepGain::IDENTITY,
    };

    /// Largest difference of any entry from `other`'s \[-\].
    pub fn distance(&self, other: &CreepGains) -> f64 {
        let mut d: f64 = 0.0;
        for (a, b) in [(&self.right, &other.right), (&self.left, &other.left)] {
            for i in 0..2 {
                for j in 0..2 {
                    d = d.max((a.force[i][j] - b.force[i][j]).abs());
                }
            }
            d = d.max((a.moment - b.moment).abs());
        }
        d
    }
}

/// The sinusoidal motion of a wheel/rail element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepMotion {
    /// Complex amplitudes of (y, ψ, ϑ) \[m\], \[rad\], \[rad\] (ϑ zero without a torsion coordinate).
    pub coordinates: [C64; 3],
    /// Angular frequency ω \[rad/s\].
    pub frequency: f64,
    /// Forward speed V \[m/s\].
    pub speed: f64,
}

/// The rows of the linear creepage kinematics of wheel `s` (+1 right, −1 left): creepages
/// (ξ, η, φ) = S·(y, ψ, ϑ) + D·(ẏ, ψ̇, ϑ̇)/V.
fn kinematics(p: &WheelRailParams, s: f64) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let (l, r0, lam) = (p.contact_half_spacing, p.rolling_radius, p.conicity);
    let spin = p.contact_angle_slope / (2.0 * r0);
    let sm = [
        [-s * lam / r0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [-spin, 0.0, 0.0],
    ];
    let dm = [
        [0.0, -s * l, -s * 0.5 * r0],
        [1.0 - r0 * p.roll_slope, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    (sm, dm)
}

/// Each wheel's creepage phasors (ξ̂, η̂, φ̂) \[-\], \[-\], \[1/m\] under `motion`, right wheel
/// first, by the linear kinematics of the element's parameters `p` (see the module docs).
pub fn creepage_phasors(p: &WheelRailParams, motion: &CreepMotion) -> [[C64; 3]; 2] {
    let q = motion.coordinates;
    let rate = C64::new(0.0, motion.frequency / motion.speed);
    let mut out = [[C64::new(0.0, 0.0); 3]; 2];
    for (w, s) in [(0, 1.0), (1, -1.0)] {
        let (sm, dm) = kinematics(p, s);
        for k in 0..3 {
            let mut c = C64::new(0.0, 0.0);
            for j in 0..3 {
                c += q[j] * sm[k][j] + q[j] * rate * dm[k][j];
            }
            out[w][k] = c;
        }
    }
    out
}

fn creepage(c: [f64; 3]) -> Creepage {
    Creepage {
        longitudinal: c[0],
        lateral: c[1],
        spin: c[2],
    }
}

/// The linear force phasor (F_x, F_y, M_z) of creepage phasor `c` for coefficients `f`.
fn linear_phasor(f: &CreepCoefficients, c: &[C64; 3]) -> [C64; 3] {
    let re = linear_forces(f, &creepage([c[0].re, c[1].re, c[2].re]));
    let im = linear_forces(f, &creepage([c[0].im, c[1].im, c[2].im]));
    [
        C64::new(re.fx, im.fx),
        C64::new(re.fy, im.fy),
        C64::new(re.mz, im.mz),
    ]
}

/// One wheel's equivalent gain for the creepage phasor `c` = (ξ̂, η̂, φ̂): the first harmonic of
/// `law` (the creep forces at a creepage) by the trapezoidal rule on `nodes` phases, over the
/// linear force phasor of the coefficients `f` (see the module docs).
///
/// # Errors
/// `InvalidInput` for fewer than 8 nodes; the errors of `law`; `Stopped` for a non-finite
/// result.
pub fn wheel_gain<L>(
    f: &CreepCoefficients,
    c: [C64; 3],
    nodes: usize,
    mut law: L,
) -> Result<WheelCreepGain>
where
    L: FnMut(&Creepage) -> Result<CreepForces>,
{
    if nodes < 8 {
        return Err(CoreError::InvalidInput {
            name: "nodes",
            value: nodes as f64,
            reason: "the describing function needs at least 8 phases per period",
        });
    }
    let a = linear_phasor(f, &c);
    let (pv, qv) = ([a[0].re, a[1].re], [a[0].im, a[1].im]);
    let pp = pv[0] * pv[0] + pv[1] * pv[1];
    let qq = qv[0] * qv[0] + qv[1] * qv[1];
    let pq = pv[0] * qv[0] + pv[1] * qv[1];
    let az2 = a[2].norm_sqr();
    if pp + qq == 0.0 && az2 == 0.0 {
        return Ok(WheelCreepGain::IDENTITY);
    }
    // Phase shift to the principal axes of the force ellipse: Re(a e^{−iφ}) is the major axis.
    let phi = 0.5 * (2.0 * pq).atan2(pp - qq);
    let rot = C64::new(phi.cos(), -phi.sin());
    let mut c: [C64; 3] = [c[0] * rot, c[1] * rot, c[2] * rot];
    let mut a2 = [a[0] * rot, a[1] * rot];
    let major = [a2[0].re, a2[1].re];
    let major_norm = major[0].hypot(major[1]);
    let minor_norm = a2[0].im.hypot(a2[1].im);
    if major_norm > 0.0 && minor_norm < MINOR_AXIS_FLOOR * major_norm && f.f11 > 0.0 && f.f22 > 0.0
    {
        // Collinear phasors: a minor axis of the floor's size, perpendicular to the line, by
        // imaginary creepages ξ, η (F_x = −f11 ξ, F_y = −f22 η + …).
        let e_perp = [-major[1] / major_norm, major[0] / major_norm];
        let target = [
            MINOR_AXIS_FLOOR * major_norm * e_perp[0],
            MINOR_AXIS_FLOOR * major_norm * e_perp[1],
        ];
        let dx = target[0] - a2[0].im;
        let dy = target[1] - a2[1].im;
        c[0] += C64::new(0.0, -dx / f.f11);
        c[1] += C64::new(0.0, -dy / f.f22);
        let a_new = linear_phasor(f, &c);
        a2 = [a_new[0], a_new[1]];
    }
    let az = linear_phasor(f, &c)[2];
    let mut b = [C64::new(0.0, 0.0); 3];
    let scale = 2.0 / nodes as f64;
    for k in 0..nodes {
        let theta = 2.0 * PI * k as f64 / nodes as f64;
        let (sn, cs) = theta.sin_cos();
        let at = |z: C64| z.re * cs - z.im * sn;
        let force = law(&creepage([at(c[0]), at(c[1]), at(c[2])]))?;
        let e = C64::new(cs, -sn) * scale;
        b[0] += e * force.fx;
        b[1] += e * force.fy;
        b[2] += e * force.mz;
    }
    // G = [Re b, Im b]·[Re a, Im a]⁻¹ (2×2).
    let (m00, m01, m10, m11) = (a2[0].re, a2[0].im, a2[1].re, a2[1].im);
    let det = m00 * m11 - m01 * m10;
    let force = if det != 0.0 && det.is_finite() {
        let inv = [[m11 / det, -m01 / det], [-m10 / det, m00 / det]];
        let bm = [[b[0].re, b[0].im], [b[1].re, b[1].im]];
        let mut g = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                g[i][j] = bm[i][0] * inv[0][j] + bm[i][1] * inv[1][j];
            }
        }
        g
    } else {
        // One force component only (a coefficient of zero): the scalar gains per component.
        let gain = |b: C64, a: C64| {
            let d = a.norm_sqr();
            if d > 0.0 {
                (b * a.conj()).re / d
            } else {
                1.0
            }
        };
        [[gain(b[0], a2[0]), 0.0], [0.0, gain(b[1], a2[1])]]
    };
    let moment = if az.norm_sqr() > 0.0 {
        (b[2] * az.conj()).re / az.norm_sqr()
    } else {
        1.0
    };
    let g = WheelCreepGain { force, moment };
    if g.force.iter().flatten().all(|v| v.is_finite()) && g.moment.is_finite() {
        Ok(g)
    } else {
        Err(CoreError::Stopped(format!(
            "creep describing function: non-finite gain {g:?} for creepages {c:?}"
        )))
    }
}

/// Rings (radial Simpson intervals, even) of the Gaussian quadrature of [`wheel_gain_gaussian`]
/// (with 1024 spokes its error against an independent quadrature is below 1e-9 on the
/// Vermeulen–Johnson law, rank-one covariances included, whose |cos θ|³ kink sets the spokes).
pub const GAUSSIAN_RINGS: usize = 600;
/// Spokes (phases) of the Gaussian quadrature.
pub const GAUSSIAN_SPOKES: usize = 1024;
/// Radius of the Gaussian quadrature in standard deviations (the mass beyond is e^{−40.5}).
const GAUSSIAN_RADIUS: f64 = 9.0;

/// One wheel's statistical-linearisation gain of creep saturation, the Gaussian counterpart of
/// [`wheel_gain`] for [`crate::analysis::statlin`]: for zero-mean jointly Gaussian creepages
/// (ξ, η) with covariance `cov` \[-\]² (spin zero), the real 2×2 matrix G on the linear creep
/// force F_lin = −(f11 ξ, f22 η) that minimises the mean-square error of G·F_lin against the law's
/// force F (Booton's rule for a vector input):
///
/// ```text
///   G = E[F F_linᵀ] · E[F_lin F_linᵀ]⁻¹
/// ```
///
/// Both expectations by quadrature in the principal axes of the force covariance, polar
/// coordinates (ρ, θ) of the standard normal: Simpson's rule on `rings` intervals of
/// ρ ∈ \[0, 9\], the trapezoidal rule on `spokes` phases. A rank-one covariance (one direction
/// only) gets a minor axis of [`MINOR_AXIS_FLOOR`] times the major one, as the sinusoidal case.
/// The moment gain is 1 (no spin).
///
/// # Errors
/// `InvalidInput` for a covariance that is not finite, symmetric and positive semi-definite, for
/// odd or too few rings or too few spokes; the errors of `law`.
pub fn wheel_gain_gaussian<L>(
    f: &CreepCoefficients,
    cov: [[f64; 2]; 2],
    rings: usize,
    spokes: usize,
    mut law: L,
) -> Result<WheelCreepGain>
where
    L: FnMut(&Creepage) -> Result<CreepForces>,
{
    if rings < 8 || !rings.is_multiple_of(2) || spokes < 8 {
        return Err(CoreError::InvalidInput {
            name: "rings",
            value: rings as f64,
            reason: "the Gaussian quadrature needs an even number >= 8 of rings and >= 8 spokes",
        });
    }
    let (sxx, sxy, syy) = (cov[0][0], cov[0][1], cov[1][1]);
    let ok = [sxx, sxy, syy, cov[1][0]].iter().all(|v| v.is_finite())
        && sxx >= 0.0
        && syy >= 0.0
        && (cov[1][0] - sxy).abs() <= 1e-12 * (sxx + syy)
        && sxx * syy - sxy * sxy >= -1e-12 * (sxx + syy).powi(2);
    if !ok {
        return Err(CoreError::InvalidInput {
            name: "cov",
            value: sxy,
            reason:
                "the creepage covariance must be finite, symmetric and positive semi-definite [-]^2",
        });
    }
    // Covariance of the linear force (F_x, F_y) = −(f11 ξ, f22 η).
    let (px, py) = (f.f11, f.f22);
    if !(px > 0.0 && py > 0.0) {
        return Err(CoreError::InvalidInput {
            name: "f11",
            value: px.min(py),
            reason: "the Gaussian creep gain needs f11 > 0 and f22 > 0 [N]",
        });
    }
    let (axx, axy, ayy) = (px * px * sxx, px * py * sxy, py * py * syy);
    if axx + ayy == 0.0 {
        return Ok(WheelCreepGain::IDENTITY);
    }
    // Principal axes of the force covariance: eigenvalues l1 >= l2, unit eigenvectors e1, e2.
    let mean = 0.5 * (axx + ayy);
    let rad = (0.25 * (axx - ayy).powi(2) + axy * axy).sqrt();
    let l1 = mean + rad;
    let l2 = (mean - rad).max(MINOR_AXIS_FLOOR * MINOR_AXIS_FLOOR * l1);
    let t = 0.5 * (2.0 * axy).atan2(axx - ayy);
    let e1 = [t.cos(), t.sin()];
    let e2 = [-t.sin(), t.cos()];
    let (s1, s2) = (l1.sqrt(), l2.sqrt());
    let h = GAUSSIAN_RADIUS / rings as f64;
    let mut ffl = [[0.0; 2]; 2];
    let mut flfl = [[0.0; 2]; 2];
    for i in 0..=rings {
        let rho = i as f64 * h;
        let w_simpson = if i == 0 || i == rings {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        // (1/2π) e^{−ρ²/2} ρ dρ dθ
        let w = w_simpson * h / 3.0 * rho * (-0.5 * rho * rho).exp() / spokes as f64;
        if w == 0.0 {
            continue;
        }
        for k in 0..spokes {
            let th = 2.0 * PI * (k as f64 + 0.5) / spokes as f64;
            let (sn, cs) = th.sin_cos();
            let (z1, z2) = (rho * cs * s1, rho * sn * s2);
            let fl = [z1 * e1[0] + z2 * e2[0], z1 * e1[1] + z2 * e2[1]];
            let c = creepage([-fl[0] / px, -fl[1] / py, 0.0]);
            let force = law(&c)?;
            let fv = [force.fx, force.fy];
            for a in 0..2 {
                for b in 0..2 {
                    ffl[a][b] += w * fv[a] * fl[b];
                    flfl[a][b] += w * fl[a] * fl[b];
                }
            }
        }
    }
    let det = flfl[0][0] * flfl[1][1] - flfl[0][1] * flfl[1][0];
    let inv = [
        [flfl[1][1] / det, -flfl[0][1] / det],
        [-flfl[1][0] / det, flfl[0][0] / det],
    ];
    let mut g = [[0.0; 2]; 2];
    for a in 0..2 {
        for b in 0..2 {
            g[a][b] = ffl[a][0] * inv[0][b] + ffl[a][1] * inv[1][b];
        }
    }
    let out = WheelCreepGain {
        force: g,
        moment: 1.0,
    };
    if g.iter().flatten().all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(CoreError::Stopped(format!(
            "creep statistical linearisation: non-finite gain {out:?} for covariance {cov:?}"
        )))
    }
}

impl WheelRailLaw {
    /// The describing function of this element's creep law under `motion`, with the element's
    /// linear parameters `p` at its operating point (the geometry's describing functions and any
    /// overrides applied) for the creepage kinematics: each wheel's gain by [`wheel_gain`] on
    /// [`DF_NODES`] phases at its centred normal force, coefficients and ellipse. The linear law
    /// gives [`CreepGains::IDENTITY`] without quadrature.
    ///
    /// # Errors
    /// `InvalidInput` for a speed that is not finite and > 0, a frequency or amplitude that is not
    /// finite; the errors of the centred contact and of the creep law.
    pub fn creep_gains(&self, p: &WheelRailParams, motion: &CreepMotion) -> Result<CreepGains> {
        if !(motion.speed.is_finite() && motion.speed > 0.0) {
            return Err(CoreError::InvalidInput {
                name: "speed",
                value: motion.speed,
                reason: "must be finite and > 0 [m/s]",
            });
        }
        if !(motion.frequency.is_finite() && motion.frequency >= 0.0) {
            return Err(CoreError::InvalidInput {
                name: "frequency",
                value: motion.frequency,
                reason: "must be finite and >= 0 [rad/s]",
            });
        }
        if let Some(z) = motion
            .coordinates
            .iter()
            .find(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(CoreError::InvalidInput {
                name: "coordinates",
                value: z.re + z.im,
                reason: "complex amplitudes of (y, psi, theta) must be finite [m, rad]",
            });
        }
        if !self.creep_law.saturates() {
            return Ok(CreepGains::IDENTITY);
        }
        let phasors = creepage_phasors(p, motion);
        let wheels = self.centred_wheels()?;
        let mut gains = [WheelCreepGain::IDENTITY; 2];
        for (w, (f, ab, n)) in wheels.iter().enumerate() {
            if n.is_nan() || *n <= 0.0 {
                continue;
            }
            gains[w] = wheel_gain(f, phasors[w], DF_NODES, |c| {
                self.creep_law
                    .forces(f, *ab, *n, self.friction, &self.material, c)
            })?;
        }
        Ok(CreepGains {
            right: gains[0],
            left: gains[1],
        })
    }
}

/// Stiffness and damping blocks of the equivalent linear element in (y, ψ, ϑ) at speed V
/// \[m/s\], as [`super::wheel_rail_gains`] but with each wheel's linear creep force F_lin replaced
/// by G·F_lin and its spin moment by the moment gain times M_z (`gains`); with
/// [`CreepGains::IDENTITY`] these are [`super::wheel_rail_gains`] (to round-off).
/// Q = −K·\[y, ψ, ϑ\] − C·\[ẏ, ψ̇, ϑ̇\]: K in \[N/m\], \[N·m/rad\], C in \[N·s/m\], \[N·m·s/rad\].
pub fn wheel_rail_gains_saturated(
    p: &WheelRailParams,
    speed: f64,
    gains: &CreepGains,
) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let c = p.creep;
    let fm = [[c.f11, 0.0, 0.0], [0.0, c.f22, c.f23], [0.0, -c.f23, c.f33]];
    let (l, r0) = (p.contact_half_spacing, p.rolling_radius);
    let mut k = [[0.0; 3]; 3];
    let mut d = [[0.0; 3]; 3];
    for (g, s) in [(&gains.right, 1.0), (&gains.left, -1.0)] {
        let gm = [
            [g.force[0][0], g.force[0][1], 0.0],
            [g.force[1][0], g.force[1][1], 0.0],
            [0.0, 0.0, g.moment],
        ];
        // Generalised forces of the wheel's (F_x, F_y, M_z).
        let t = [
            [0.0, 1.0, 0.0],
            [-s * l, 0.0, 1.0],
            [-0.5 * s * r0, 0.0, 0.0],
        ];
        let (sm, dm) = kinematics(p, s);
        let tgf = mul(&mul(&t, &gm), &fm);
        let ks = mul(&tgf, &sm);
        let ds = mul(&tgf, &dm);
        for i in 0..3 {
            for j in 0..3 {
                k[i][j] += ks[i][j];
                d[i][j] += ds[i][j] / speed;
            }
        }
    }
    k[0][0] += p.gravitational_stiffness;
    k[1][1] += p.gravitational_yaw_stiffness;
    (k, d)
}

fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (0..3).map(|m| a[i][m] * b[m][j]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::wheel_rail::{vermeulen_johnson, wheel_rail_gains};
    use crate::model::CreepCoefficients as Coeffs;
    use freightdyn_contact::creep::KalkerCoefficients;

    const MU_N: f64 = 0.15 * 66_820.0;

    fn coeffs(f11: f64, f22: f64, f23: f64, f33: f64) -> CreepCoefficients {
        CreepCoefficients {
            f11,
            f22,
            f23,
            f33,
            kalker: KalkerCoefficients {
                c11: f64::NAN,
                c22: f64::NAN,
                c23: f64::NAN,
                c33: f64::NAN,
            },
        }
    }

    fn params() -> WheelRailParams {
        WheelRailParams {
            creep: Coeffs {
                f11: 6.73e6,
                f22: 6.12e6,
                f23: 1.2e3,
                f33: 21.0,
            },
            conicity: 0.15,
            rolling_radius: 0.4572,
            contact_half_spacing: 0.7163,
            gravitational_stiffness: 3.1e5,
            gravitational_yaw_stiffness: -4.0e4,
            contact_angle_slope: 6.5,
            roll_slope: 0.11,
        }
    }

    /// The Vermeulen–Johnson saturation s(u)/(μN) of u = |F_lin|/(μN), restated from
    /// refdata/cooperrider/README.md.
    fn vj_s(u: f64) -> f64 {
        if u < 3.0 {
            u - u * u / 3.0 + u * u * u / 27.0
        } else {
            1.0
        }
    }

    /// The scalar describing function of the V–J law for one creepage component of peak
    /// u = U (F_lin = U·μN·cos θ): N = (4/(πU))∫₀^{π/2} s(U cos θ) cos θ dθ in closed form.
    fn vj_df_closed(u: f64) -> f64 {
        if u <= 3.0 {
            return 1.0 - 8.0 * u / (9.0 * PI) + u * u / 36.0;
        }
        let t0 = (3.0 / u).acos();
        let h = PI / 2.0;
        let i2 = |t: f64| t / 2.0 + (2.0 * t).sin() / 4.0;
        let i3 = |t: f64| t.sin() - t.sin().powi(3) / 3.0;
        let i4 = |t: f64| 3.0 * t / 8.0 + (2.0 * t).sin() / 4.0 + (4.0 * t).sin() / 32.0;
        let tail = u * (i2(h) - i2(t0)) - u * u / 3.0 * (i3(h) - i3(t0))
            + u.powi(3) / 27.0 * (i4(h) - i4(t0));
        4.0 / (PI * u) * (t0.sin() + tail)
    }

    /// Largest |G_ij − expected_ij| of a gain's force block, row by row \[-\].
    fn force_gain_error(g: &WheelCreepGain, expected: [f64; 4]) -> f64 {
        g.force
            .iter()
            .flatten()
            .zip(expected)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    fn vj_gain(f: &CreepCoefficients, c: [C64; 3]) -> WheelCreepGain {
        wheel_gain(f, c, DF_NODES, |cr| {
            Ok(vermeulen_johnson(f, cr, 66_820.0, 0.15))
        })
        .unwrap()
    }

    #[test]
    fn identity_gains_give_the_linear_element() {
        let p = params();
        for v in [3.0, 27.0, 80.0] {
            let (k0, d0) = wheel_rail_gains(&p, v);
            let (k1, d1) = wheel_rail_gains_saturated(&p, v, &CreepGains::IDENTITY);
            for i in 0..3 {
                for j in 0..3 {
                    let tk = 1e-12 * k0.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
                    let td = 1e-12 * d0.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
                    assert!(
                        (k0[i][j] - k1[i][j]).abs() <= tk,
                        "K[{i}][{j}] {} {}",
                        k0[i][j],
                        k1[i][j]
                    );
                    assert!(
                        (d0[i][j] - d1[i][j]).abs() <= td,
                        "C[{i}][{j}] {} {}",
                        d0[i][j],
                        d1[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn the_linear_law_has_unit_gain() {
        let f = coeffs(6.73e6, 6.12e6, 1.2e3, 21.0);
        let c = [
            C64::new(1e-3, -2e-4),
            C64::new(3e-4, 7e-4),
            C64::new(0.01, 0.002),
        ];
        let g = wheel_gain(&f, c, 64, |cr| Ok(linear_forces(&f, cr))).unwrap();
        let e = force_gain_error(&g, [1.0, 0.0, 0.0, 1.0]);
        assert!(e < 1e-13, "{g:?}");
        assert!((g.moment - 1.0).abs() < 1e-13);
    }

    #[test]
    fn one_component_alone_is_the_closed_form_describing_function() {
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        for u in [0.01, 0.5, 1.0, 2.0, 2.9, 3.0, 3.5, 6.0, 25.0] {
            let expect = vj_df_closed(u);
            // ξ alone (peak linear force U·μN), with an arbitrary phase.
            let amp = u * MU_N / f.f11;
            let z = C64::new(0.6, -0.8) * amp;
            let g = vj_gain(&f, [z, C64::new(0.0, 0.0), C64::new(0.0, 0.0)]);
            assert!(
                (g.force[0][0] - expect).abs() < 1e-8,
                "U = {u}: {} vs {expect}",
                g.force[0][0]
            );
            assert!(g.force[1][0].abs() < 1e-8, "{g:?}");
            // η alone.
            let amp = u * MU_N / f.f22;
            let g = vj_gain(
                &f,
                [C64::new(0.0, 0.0), C64::new(0.0, amp), C64::new(0.0, 0.0)],
            );
            assert!(
                (g.force[1][1] - expect).abs() < 1e-8,
                "U = {u}: {} vs {expect}",
                g.force[1][1]
            );
            assert!(g.force[0][1].abs() < 1e-8, "{g:?}");
        }
    }

    #[test]
    fn small_amplitude_gives_the_linear_coefficients() {
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        let c = [
            C64::new(1e-15, 3e-16),
            C64::new(-2e-16, 9e-16),
            C64::new(0.0, 0.0),
        ];
        let g = vj_gain(&f, c);
        let e = force_gain_error(&g, [1.0, 0.0, 0.0, 1.0]);
        // G − I = O(u), u ≈ 1e-12 here.
        assert!(e < 1e-11, "{g:?}");
    }

    #[test]
    fn on_a_circle_the_gain_is_the_secant_of_the_saturation() {
        // F_lin(t) = U μN (cos θ, −sin θ): |F_lin| = U μN at every phase, F = s(U)/U · F_lin.
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        for u in [0.3, 1.7, 3.0, 8.0] {
            let c = [
                C64::new(u * MU_N / f.f11, 0.0),
                C64::new(0.0, u * MU_N / f.f22),
                C64::new(0.0, 0.0),
            ];
            let g = vj_gain(&f, c);
            let s = vj_s(u) / u;
            let e = force_gain_error(&g, [s, 0.0, 0.0, s]);
            assert!(e < 1e-12, "U = {u}: {g:?} vs {s}");
        }
    }

    /// The first harmonic of the V–J force on an ellipse by a composite Simpson rule on 200 000
    /// intervals of the restated law: b = G a to 1e-8 of |a|.
    #[test]
    fn elliptic_gain_reproduces_an_independent_first_harmonic() {
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        let c = [
            C64::new(8e-4, 3e-4),
            C64::new(-2e-4, 9e-4),
            C64::new(0.0, 0.0),
        ];
        let g = vj_gain(&f, c);
        let n = 200_000;
        let h = 2.0 * PI / n as f64;
        let mut b = [C64::new(0.0, 0.0); 2];
        for k in 0..=n {
            let th = k as f64 * h;
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let (sn, cs) = th.sin_cos();
            let x = -f.f11 * (c[0].re * cs - c[0].im * sn);
            let y = -f.f22 * (c[1].re * cs - c[1].im * sn);
            let lin = x.hypot(y);
            let k_sat = if lin > 0.0 {
                MU_N * vj_s(lin / MU_N) / lin
            } else {
                1.0
            };
            let e = C64::new(cs, -sn) * (w * h / 3.0 / PI);
            b[0] += e * (k_sat * x);
            b[1] += e * (k_sat * y);
        }
        let a = [c[0] * -f.f11, c[1] * -f.f22];
        let scale = a[0].norm().max(a[1].norm());
        for (i, (row, bi)) in g.force.iter().zip(b).enumerate() {
            let ga = a[0] * row[0] + a[1] * row[1];
            assert!((ga - bi).norm() < 1e-8 * scale, "row {i}: {ga} vs {bi}");
        }
        // Saturation: the gains lie below 1 and G is not the identity.
        assert!(g.force[0][0] < 0.9 && g.force[1][1] < 0.9, "{g:?}");
    }

    #[test]
    fn nearly_collinear_phasors_give_a_continuous_gain() {
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        let base = [C64::new(8e-4, 0.0), C64::new(5e-4, 0.0), C64::new(0.0, 0.0)];
        let g0 = vj_gain(&f, base);
        for eps in [1e-7, 1e-5, 1e-4] {
            let c = [base[0], base[1] + C64::new(0.0, eps * 5e-4), base[2]];
            let g = vj_gain(&f, c);
            let [[g11, g12], [g21, g22]] = g0.force;
            let d = force_gain_error(&g, [g11, g12, g21, g22]);
            assert!(d < 1e-3 + 50.0 * eps, "eps {eps}: {g:?} vs {g0:?}");
        }
    }

    #[test]
    fn too_few_nodes_and_bad_motion_are_refused() {
        let f = coeffs(1.0, 1.0, 0.0, 0.0);
        let z = C64::new(1.0, 0.0);
        assert!(wheel_gain(&f, [z, z, z], 4, |c| Ok(linear_forces(&f, c))).is_err());
    }
    fn vj_gauss(f: &CreepCoefficients, cov: [[f64; 2]; 2]) -> WheelCreepGain {
        wheel_gain_gaussian(f, cov, GAUSSIAN_RINGS, GAUSSIAN_SPOKES, |c| {
            Ok(vermeulen_johnson(f, c, 66_820.0, 0.15))
        })
        .unwrap()
    }

    /// Simpson's rule of `g` on [0, b] with n (even) intervals.
    fn simpson(g: impl Fn(f64) -> f64, b: f64, n: usize) -> f64 {
        let h = b / n as f64;
        let s: f64 = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * g(i as f64 * h)
            })
            .sum();
        s * h / 3.0
    }

    #[test]
    fn gaussian_one_component_is_booton_gain() {
        // ξ alone with force RMS σ = U μN: N = E[F x]/σ² = 2∫₀^∞ μN s(x/μN) x φ_σ(x) dx / σ².
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        for u in [0.01, 0.4, 1.0, 3.0, 10.0] {
            let sigma = u * MU_N;
            let expect =
                2.0 * simpson(
                    |x| {
                        MU_N * vj_s(x / MU_N) * x * (-0.5 * (x / sigma).powi(2)).exp()
                            / (sigma * (2.0 * PI).sqrt())
                    },
                    12.0 * sigma,
                    200_000,
                ) / (sigma * sigma);
            let s_xi = sigma / f.f11;
            let g = vj_gauss(&f, [[s_xi * s_xi, 0.0], [0.0, 0.0]]);
            assert!(
                (g.force[0][0] - expect).abs() < 1e-8,
                "U = {u}: {} vs {expect}",
                g.force[0][0]
            );
            assert!(g.force[1][0].abs() < 1e-8, "{g:?}");
            let s_eta = sigma / f.f22;
            let g = vj_gauss(&f, [[0.0, 0.0], [0.0, s_eta * s_eta]]);
            assert!(
                (g.force[1][1] - expect).abs() < 1e-8,
                "U = {u}: {} vs {expect}",
                g.force[1][1]
            );
        }
    }

    #[test]
    fn gaussian_isotropic_gain_is_the_rayleigh_average() {
        // Equal force RMS σ in x and y, uncorrelated: |F_lin| is Rayleigh(σ) and
        // G = E[s(r) r]/(2σ²)·I.
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        for u in [0.3, 1.5, 6.0] {
            let sigma = u * MU_N;
            let e = simpson(
                |r| {
                    MU_N * vj_s(r / MU_N) * r * r / (sigma * sigma)
                        * (-0.5 * (r / sigma).powi(2)).exp()
                },
                12.0 * sigma,
                200_000,
            );
            let expect = e / (2.0 * sigma * sigma);
            let cov = [
                [(sigma / f.f11).powi(2), 0.0],
                [0.0, (sigma / f.f22).powi(2)],
            ];
            let g = vj_gauss(&f, cov);
            let d = force_gain_error(&g, [expect, 0.0, 0.0, expect]);
            assert!(d < 1e-8, "U = {u}: {g:?} vs {expect}");
        }
    }

    #[test]
    fn gaussian_small_rms_gives_the_linear_coefficients_and_bad_input_is_refused() {
        let f = coeffs(6.73e6, 6.12e6, 0.0, 0.0);
        let g = vj_gauss(&f, [[1e-30, 3e-31], [3e-31, 2e-30]]);
        let d = force_gain_error(&g, [1.0, 0.0, 0.0, 1.0]);
        assert!(d < 1e-10, "{g:?}");
        let lin = |c: &Creepage| Ok(linear_forces(&f, c));
        assert!(wheel_gain_gaussian(&f, [[1.0, 2.0], [2.0, 1.0]], 600, 64, lin).is_err());
        assert!(wheel_gain_gaussian(&f, [[1.0, 0.0], [0.0, 1.0]], 7, 64, lin).is_err());
    }
}
