//! Tests of the nonlinear wheel/rail element against its linear gains, the creep module's
//! solvers and closed forms.

use super::*;
use crate::analysis::linear::Excitation;
use crate::model::{
    ConstraintFunctions, CreepLaw, CreepTableTheory, EllipseSemiAxes, FlangeSpring,
    WheelRailContact,
};
use crate::CoreError;
use freightdyn_contact::creep::{fastsim_totals, CreepMaterial, FastsimInput};
use freightdyn_contact::geometry::{ConstraintTable, Geometry, SearchOptions, Track};
use freightdyn_contact::profile::builtin;

const V: f64 = 27.0;

/// A wheel/rail element's parameters with every term non-zero (shared with the linearisation
/// tests).
pub(crate) fn params() -> WheelRailParams {
    WheelRailParams {
        creep: CreepCoefficients {
            f11: 9.0e6,
            f22: 8.0e6,
            f23: 1.5e4,
            f33: 60.0,
        },
        conicity: 0.07,
        rolling_radius: 0.42,
        contact_half_spacing: 0.75,
        gravitational_stiffness: 2.0e5,
        gravitational_yaw_stiffness: -3.0e4,
        contact_angle_slope: 9.0,
        roll_slope: -0.09,
    }
}

fn law(
    p: WheelRailParams,
    g: Option<ConstraintFunctions>,
    c: Option<WheelRailContact>,
) -> WheelRailLaw {
    WheelRailLaw::new(p, g.map(Box::new), c.as_ref(), 1.0, "test").unwrap()
}

fn q(l: &WheelRailLaw, x: [f64; 6]) -> [f64; 3] {
    let mut out = WheelsetForces::default();
    l.forces(
        &WheelsetState::from_array(x),
        V,
        &TrackInputs::default(),
        &mut out,
    )
    .unwrap();
    out.generalised
}

/// Central-difference Jacobian of Q (3) wrt the state (6) at the centred position, steps `h`.
fn jacobian(l: &WheelRailLaw, h: [f64; 6]) -> [[f64; 6]; 3] {
    let mut j = [[0.0; 6]; 3];
    for c in 0..6 {
        let mut xp = [0.0; 6];
        let mut xm = [0.0; 6];
        xp[c] = h[c];
        xm[c] = -h[c];
        let (a, b) = (q(l, xp), q(l, xm));
        for r in 0..3 {
            j[r][c] = (a[r] - b[r]) / (2.0 * h[c]);
        }
    }
    j
}

/// Largest |J − (−\[K C\])| relative to the largest entry of the row \[K C\], over the rows.
fn mismatch(j: &[[f64; 6]; 3], p: &WheelRailParams, rows: &[usize]) -> f64 {
    let (k, c) = wheel_rail_gains(p, V);
    let mut worst = 0.0f64;
    for &r in rows {
        let g: Vec<f64> = k[r].iter().chain(c[r].iter()).map(|v| -v).collect();
        let scale = g.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for col in 0..6 {
            worst = worst.max((j[r][col] - g[col]).abs() / scale);
        }
    }
    worst
}

const STEPS: [f64; 6] = [1e-7, 1e-8, 1e-8, 1e-6, 1e-6, 1e-6];

/// Constraint functions linear in y with the slopes of `p`, over ±20 mm (shared with the
/// linearisation tests).
pub(crate) fn linear_table(p: &WheelRailParams) -> ConstraintFunctions {
    let y: Vec<f64> = (0..81).map(|i| -0.02 + 0.0005 * i as f64).collect();
    ConstraintFunctions {
        delta_r: y.iter().map(|v| 2.0 * p.conicity * v).collect(),
        contact_angle_difference: y.iter().map(|v| p.contact_angle_slope * v).collect(),
        roll: y.iter().map(|v| p.roll_slope * v).collect(),
        lateral_force: y.iter().map(|v| -p.gravitational_stiffness * v).collect(),
        y,
        right: None,
        left: None,
    }
}

fn tabulated(p: &WheelRailParams) -> WheelRailParams {
    WheelRailParams {
        conicity: 0.0,
        gravitational_stiffness: 0.0,
        contact_angle_slope: 0.0,
        roll_slope: 0.0,
        ..*p
    }
}

#[test]
fn linear_creep_jacobian_is_the_linear_gains() {
    let p = params();
    let numeric = law(p, None, None);
    let e = mismatch(&jacobian(&numeric, STEPS), &p, &[0, 1, 2]);
    assert!(e < 1e-6, "numeric geometry: {e:e}");
    let table = law(tabulated(&p), Some(linear_table(&p)), None);
    let e = mismatch(&jacobian(&table, STEPS), &p, &[0, 1, 2]);
    assert!(e < 1e-6, "linear table: {e:e}");
    // The element's own gains at any amplitude inside a linear table are the numbers.
    let g = table.gains(Excitation::Sinusoidal, 0.004).unwrap();
    assert!((g.conicity - p.conicity).abs() < 1e-12);
    assert!((g.gravitational_stiffness - p.gravitational_stiffness).abs() < 1e-6);
    assert_eq!(numeric.gains(Excitation::Gaussian, 0.004).unwrap(), p);
}

fn saturating(law_kind: CreepLaw) -> WheelRailContact {
    WheelRailContact {
        creep_law: law_kind,
        friction_coefficient: Some(0.3),
        axle_load: Some(1.4e5),
        ellipse: Some(EllipseSemiAxes {
            a: 6.0e-3,
            b: 4.0e-3,
        }),
        ..WheelRailContact::default()
    }
}

#[test]
fn saturating_laws_have_the_linear_gains_at_small_creepage() {
    let p = params();
    // The saturation cubic is C¹ but not C² at zero creepage: a central difference of step h is
    // off by u(h)/3 (u = |F_lin|/(μN)), so the steps are 100 times smaller here.
    let steps = STEPS.map(|h| 1e-2 * h);
    let she = law(p, None, Some(saturating(CreepLaw::ShenHedrickElkins)));
    let e = mismatch(&jacobian(&she, steps), &p, &[0, 1, 2]);
    assert!(e < 1e-6, "Shen-Hedrick-Elkins: {e:e}");
    let no_spin = WheelRailParams {
        creep: CreepCoefficients {
            f23: 0.0,
            f33: 0.0,
            ..p.creep
        },
        ..p
    };
    let vj = law(no_spin, None, Some(saturating(CreepLaw::VermeulenJohnson)));
    let e = mismatch(&jacobian(&vj, steps), &no_spin, &[0, 1, 2]);
    assert!(e < 1e-6, "Vermeulen-Johnson: {e:e}");
    // Polach with Kalker's coefficients at its ellipse: its lateral spin force tends to f23·φ, it
    // has no spin moment (Q_ψ row: f23 = f33 = 0; Q_y row: f33 does not enter).
    let m = CreepMaterial::equal(2.1e11 / 2.56, 0.28).unwrap();
    let k = freightdyn_contact::creep::creep_coefficients(6.0e-3, 4.0e-3, &m, 1.0).unwrap();
    let pk = WheelRailParams {
        creep: CreepCoefficients {
            f11: k.f11,
            f22: k.f22,
            f23: k.f23,
            f33: 0.0,
        },
        ..p
    };
    let pol = law(
        pk,
        None,
        Some(saturating(CreepLaw::Polach { k_a: 1.0, k_s: 1.0 })),
    );
    let j = jacobian(&pol, steps);
    let e_y = mismatch(&j, &pk, &[0, 2]);
    let pk0 = WheelRailParams {
        creep: CreepCoefficients {
            f23: 0.0,
            ..pk.creep
        },
        ..pk
    };
    let e_psi = mismatch(&j, &pk0, &[1]);
    assert!(e_y < 1e-6 && e_psi < 1e-6, "Polach: {e_y:e} {e_psi:e}");
}

#[test]
fn vermeulen_johnson_matches_its_closed_form() {
    // The Cooperrider form: ξR = √((ξx/φ)² + (ξy/ψ)²), u = G π a b ξR/(μN), F_R cubic, with
    // f11 = Gπab/φ, f22 = Gπab/ψ; here G, a, b, φ, ψ chosen freely.
    let (g, a, b, phi, psi, mu, n) = (8.2e10, 5.0e-3, 4.0e-3, 1.0 / 4.1, 1.0 / 3.6, 0.25, 6.0e4);
    let gpab = g * std::f64::consts::PI * a * b;
    let f = freightdyn_contact::creep::CreepCoefficients {
        f11: gpab / phi,
        f22: gpab / psi,
        f23: 0.0,
        f33: 0.0,
        kalker: freightdyn_contact::creep::kalker_coefficients(1.0, 0.28).unwrap(),
    };
    for (xx, xy) in [
        (1e-5, 0.0),
        (2e-4, -1e-4),
        (-1e-3, 3e-3),
        (0.02, 0.01),
        (0.0, -0.05),
    ] {
        let xr = ((xx / phi).powi(2) + (xy / psi).powi(2)).sqrt();
        let u = gpab * xr / (mu * n);
        let fr = if u < 3.0 {
            mu * n * (u - u * u / 3.0 + u * u * u / 27.0)
        } else {
            mu * n
        };
        let c = freightdyn_contact::creep::Creepage {
            longitudinal: xx,
            lateral: xy,
            spin: 0.3,
        };
        let got = vermeulen_johnson(&f, &c, n, mu);
        let (ex, ey) = (-fr * (xx / phi) / xr, -fr * (xy / psi) / xr);
        assert!((got.fx - ex).abs() < 1e-9 * mu * n, "{} vs {ex}", got.fx);
        assert!((got.fy - ey).abs() < 1e-9 * mu * n, "{} vs {ey}", got.fy);
        assert!(got.mz.abs() < f64::MIN_POSITIVE);
    }
}

#[test]
fn flange_spring_is_a_dead_band() {
    let zero = WheelRailParams {
        creep: CreepCoefficients {
            f11: 0.0,
            f22: 0.0,
            f23: 0.0,
            f33: 0.0,
        },
        conicity: 0.0,
        gravitational_stiffness: 0.0,
        gravitational_yaw_stiffness: 0.0,
        contact_angle_slope: 0.0,
        roll_slope: 0.0,
        ..params()
    };
    let (delta, k0) = (9.1e-3, 1.46e7);
    let c = WheelRailContact {
        flange: Some(FlangeSpring {
            clearance: delta,
            stiffness: k0,
        }),
        ..WheelRailContact::default()
    };
    let l = law(zero, None, Some(c));
    for y in [-0.02, -0.0095, -0.009, 0.0, 0.005, 0.0091, 0.0093, 0.015] {
        let expect = if y > delta {
            -k0 * (y - delta)
        } else if y < -delta {
            -k0 * (y + delta)
        } else {
            0.0
        };
        let got = q(&l, [y, 0.0, 0.0, 0.0, 0.0, 0.0])[0];
        assert!(
            (got - expect).abs() <= 1e-9 * k0 * 1e-3,
            "y = {y}: {got} vs {expect}"
        );
        let mut out = WheelsetForces::default();
        let st = WheelsetState {
            y,
            ..WheelsetState::default()
        };
        l.forces(&st, V, &TrackInputs::default(), &mut out).unwrap();
        assert_eq!(out.right.flange, y > delta);
        assert_eq!(out.left.flange, y < -delta);
    }
    // Its describing function is the dead band's, in the gains' k_gy.
    let g = l.gains(Excitation::Sinusoidal, 0.02).unwrap();
    let x = delta / 0.02;
    let expect = k0 * (1.0 - 2.0 / std::f64::consts::PI * (x.asin() + x * (1.0 - x * x).sqrt()));
    assert!((g.gravitational_stiffness - expect).abs() < 1e-9 * k0);
}

fn profile_table() -> ConstraintTable {
    let w = builtin("CONE_1_20").unwrap();
    let r = builtin("CROWNED_RAIL").unwrap();
    let g = Geometry::new(&w, &w, &r, &r, &Track::default(), &SearchOptions::default()).unwrap();
    g.table_range(-0.012, 0.012, 0.0005).unwrap()
}

#[test]
fn statics_give_the_tables_gravitational_force() {
    let t = profile_table();
    let w = 1.4e5;
    let g = ConstraintFunctions::from_table(&t, w, true);
    let c = WheelRailContact {
        axle_load: Some(w),
        ..WheelRailContact::default()
    };
    let p = WheelRailParams {
        rolling_radius: t.states[t.len() / 2].right.radius,
        ..tabulated(&params())
    };
    // Zero creep coefficients and yaw stiffness: Q_y is the normal forces' lateral components.
    let p = WheelRailParams {
        creep: CreepCoefficients {
            f11: 0.0,
            f22: 0.0,
            f23: 0.0,
            f33: 0.0,
        },
        gravitational_yaw_stiffness: 0.0,
        ..p
    };
    let l = law(p, Some(g), Some(c));
    let mut worst = 0.0f64;
    for (i, y) in t.y.iter().enumerate() {
        let got = q(&l, [*y, 0.0, 0.0, 0.0, 0.0, 0.0])[0];
        let expect = w * t.gravitational_force_per_load[i];
        worst = worst.max((got - expect).abs());
    }
    assert!(worst <= 1e-9 * w, "largest difference {worst} N");
    // Beyond the table: a typed error.
    let mut out = WheelsetForces::default();
    let st = WheelsetState {
        y: 0.02,
        ..WheelsetState::default()
    };
    let err = l
        .forces(&st, V, &TrackInputs::default(), &mut out)
        .unwrap_err();
    assert!(matches!(err, CoreError::InvalidInput { .. }), "{err}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let l = law(params(), None, None);
    let mut out = WheelsetForces::default();
    let st = WheelsetState {
        yaw: f64::NAN,
        ..WheelsetState::default()
    };
    for (s, v) in [
        (st, V),
        (WheelsetState::default(), 0.0),
        (WheelsetState::default(), -3.0),
    ] {
        let err = l
            .forces(&s, v, &TrackInputs::default(), &mut out)
            .unwrap_err();
        assert!(matches!(err, CoreError::InvalidInput { .. }), "{err}");
    }
    // A speed prepared for the simulator's entry points: checked once, named in the error.
    for v in [0.0, -3.0, f64::NAN, f64::INFINITY] {
        let err = l.rolling_speed(v).unwrap_err();
        assert!(
            matches!(err, CoreError::InvalidInput { name: "speed", .. }),
            "{err}"
        );
    }
    let rs = l.rolling_speed(V).unwrap();
    assert_eq!(rs.speed().to_bits(), V.to_bits());
    assert_eq!(rs.spin().to_bits(), (V / l.params.rolling_radius).to_bits());
    let inputs = TrackInputs {
        gauge: f64::INFINITY,
        ..TrackInputs::default()
    };
    assert!(l
        .forces(&WheelsetState::default(), V, &inputs, &mut out)
        .is_err());
    // Saturating laws without friction, Polach without an ellipse, VJ with spin coefficients.
    for c in [
        WheelRailContact {
            creep_law: CreepLaw::ShenHedrickElkins,
            ..Default::default()
        },
        WheelRailContact {
            ellipse: None,
            ..saturating(CreepLaw::Polach { k_a: 1.0, k_s: 1.0 })
        },
        saturating(CreepLaw::VermeulenJohnson),
    ] {
        assert!(WheelRailLaw::new(params(), None, Some(&c), 1.0, "x").is_err());
    }
}

#[test]
fn creep_table_law_equals_the_solver_to_the_interpolation_error() {
    // A small FASTSIM table; the element's per-wheel forces against FASTSIM at the element's own
    // creepages, ellipse and load.
    let c = saturating(CreepLaw::Table {
        theory: CreepTableTheory::Fastsim,
        ellipse_ratios: Some(vec![1.5]),
        points: Some(15),
        range: Some([1.5, 1.5, 8.0]),
        grid: Some(12),
    });
    let l = law(params(), None, Some(c));
    let mut out = WheelsetForces::default();
    let mut worst = 0.0f64;
    for x in [
        [2e-3, 1e-3, 0.0, 0.01, -0.02, 0.0],
        [-4e-3, -2e-3, 0.0, -0.05, 0.03, 0.0],
        [1e-4, 3e-4, 0.0, 0.0, 0.0, 0.0],
    ] {
        l.forces(
            &WheelsetState::from_array(x),
            V,
            &TrackInputs::default(),
            &mut out,
        )
        .unwrap();
        for d in [out.right, out.left] {
            let mut inp = FastsimInput::new(
                d.semi_axes[0],
                d.semi_axes[1],
                d.normal_force,
                0.3,
                l.material,
                d.creepage,
            );
            inp.nx = 12;
            inp.ny = 12;
            let t = fastsim_totals(&inp).unwrap();
            let mun = 0.3 * d.normal_force;
            let ResolvedCreepLaw::Table(table) = &l.creep_law else {
                panic!("a table law")
            };
            let direct = table
                .forces(
                    d.semi_axes[0],
                    d.semi_axes[1],
                    d.normal_force,
                    0.3,
                    l.material.shear_modulus,
                    &d.creepage,
                )
                .unwrap();
            assert!((direct.fx - d.forces.fx).abs() <= 1e-12 * mun);
            assert!((direct.fy - d.forces.fy).abs() <= 1e-12 * mun);
            assert!((direct.mz - d.forces.mz).abs() <= 1e-12 * mun);
            worst = worst
                .max((d.forces.fx - t.fx).abs() / mun)
                .max((d.forces.fy - t.fy).abs() / mun);
        }
    }
    // The table's own interpolation error against FASTSIM (15 points per axis, t|t| spacing;
    // coarse near zero creepage), measured, not the element's: reported in
    // docs/validation/wheel_rail.md.
    eprintln!("creep table vs FASTSIM: largest |dF|/(mu N) = {worst:e}");
    assert!(worst.is_finite());
}

#[test]
fn fastsim_and_exact_laws_solve_each_wheel_at_its_ellipse() {
    // The per-evaluation laws: each wheel's forces are the solver's at the element's creepages,
    // ellipse and load (the wiring), saturate at μN at large creepage, and tend to Kalker's
    // linear forces at small creepage (the independent reference: Table E.3 at the ellipse).
    let fast = law(
        params(),
        None,
        Some(saturating(CreepLaw::Fastsim { grid: 16 })),
    );
    let ex = law(
        params(),
        None,
        Some(saturating(CreepLaw::Exact { grid: 11 })),
    );
    let mut out = WheelsetForces::default();
    let x = [2e-3, 1e-3, 0.0, 0.01, -0.02, 0.0];
    fast.forces(
        &WheelsetState::from_array(x),
        V,
        &TrackInputs::default(),
        &mut out,
    )
    .unwrap();
    for d in [out.right, out.left] {
        let mut inp = FastsimInput::new(
            d.semi_axes[0],
            d.semi_axes[1],
            d.normal_force,
            0.3,
            fast.material,
            d.creepage,
        );
        inp.nx = 16;
        inp.ny = 16;
        let t = fastsim_totals(&inp).unwrap();
        assert_eq!(
            [t.fx, t.fy, t.mz].map(f64::to_bits),
            [d.forces.fx, d.forces.fy, d.forces.mz].map(f64::to_bits)
        );
    }
    // Large lateral creepage (a yaw of 0.05 rad): |F| = μN to rounding.
    fast.forces(
        &WheelsetState::from_array([0.0, 0.05, 0.0, 0.0, 0.0, 0.0]),
        V,
        &TrackInputs::default(),
        &mut out,
    )
    .unwrap();
    for d in [out.right, out.left] {
        let f = d.forces.fx.hypot(d.forces.fy);
        assert!(
            (f - 0.3 * d.normal_force).abs() <= 1e-9 * d.normal_force,
            "{f}"
        );
    }
    // Small creepage: within 3 % of Kalker's linear Fy (FASTSIM's three flexibilities give the
    // linear limit for ξ and η up to the O(1/n²) discretisation error).
    let small = [0.0, 1e-6, 0.0, 0.0, 0.0, 0.0];
    for l in [&fast, &ex] {
        l.forces(
            &WheelsetState::from_array(small),
            V,
            &TrackInputs::default(),
            &mut out,
        )
        .unwrap();
        let d = out.right;
        let k = freightdyn_contact::creep::kalker_coefficients(
            d.semi_axes[0] / d.semi_axes[1],
            l.material.poisson_ratio,
        )
        .unwrap();
        let s = d.semi_axes[0] * d.semi_axes[1];
        let f22 = l.material.shear_modulus * s * k.c22;
        let linear = -f22 * d.creepage.lateral;
        assert!(
            (d.forces.fy - linear).abs() <= 0.03 * linear.abs(),
            "{} vs {linear}",
            d.forces.fy
        );
    }
    // Grids outside the solvers' ranges are refused when the element is built.
    for c in [CreepLaw::Fastsim { grid: 0 }, CreepLaw::Exact { grid: 3 }] {
        assert!(WheelRailLaw::new(params(), None, Some(&saturating(c)), 1.0, "x").is_err());
    }
}

/// The element on a profile table with curvature columns, an axle load and `law_kind`, Kalker's
/// coefficients at each wheel's own ellipse.
fn profile_element(law_kind: CreepLaw) -> (WheelRailLaw, ConstraintTable) {
    let t = profile_table();
    let w = 1.4e5;
    let g = ConstraintFunctions::from_table(&t, w, true);
    assert!(g.right.as_ref().is_some_and(|c| c.has_curvatures()));
    let c = WheelRailContact {
        creep_at_ellipse: true,
        ..saturating(law_kind)
    };
    let p = WheelRailParams {
        rolling_radius: t.states[t.len() / 2].right.radius,
        ..tabulated(&params())
    };
    (law(p, Some(g), Some(c)), t)
}

#[test]
#[allow(clippy::float_cmp)] // a lifted wheel's forces are exact zeros
fn ellipse_and_forces_equal_the_fresh_hertz_solve() {
    // The per-call path (the ellipse's shape from the fitted Hertz functions and its size from
    // the wheel's own load, Kalker's coefficients from the table read at ν once, FASTSIM given
    // those coefficients) against the path it replaced: a fresh Hertz solve at each wheel's
    // normal force, kalker_coefficients at that ellipse, FASTSIM from scratch. States on and
    // between the geometry table's rows, deterministic pseudo-random rates and yaw; asserted
    // 1e-9 relative for the semi-axes and 1e-9 of μN for the forces (the brief's tolerance).
    use freightdyn_contact::creep::kalker_coefficients;
    use freightdyn_contact::hertz_relative;
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for law_kind in [
        CreepLaw::Fastsim { grid: 10 },
        CreepLaw::Linear,
        CreepLaw::ShenHedrickElkins,
    ] {
        let (l, t) = profile_element(law_kind);
        let (mut worst_ab, mut worst_f, mut lifted) = (0.0f64, 0.0f64, 0usize);
        let mut out = WheelsetForces::default();
        for i in 0..400 {
            // Every fourth state exactly on a row (within ±4.5 mm), the others anywhere
            // within ±9 mm.
            let y = if i % 4 == 0 {
                t.y[t.len() / 2 + (i / 4) % 19 - 9]
            } else {
                9e-3 * uniform()
            };
            let state = WheelsetState {
                y,
                yaw: 2e-3 * uniform(),
                torsion: 0.0,
                lateral_rate: 0.05 * uniform(),
                yaw_rate: 0.05 * uniform(),
                torsion_rate: 0.0,
            };
            l.forces(&state, V, &TrackInputs::default(), &mut out)
                .unwrap();
            let ps = l.pose(y, y, y).unwrap();
            for (d, wc) in [(out.right, ps.wheels[0]), (out.left, ps.wheels[1])] {
                let n = d.normal_force;
                if n <= 0.0 {
                    // A lifted wheel (flange contact of the other one): no ellipse, no force.
                    assert_eq!([d.forces.fx, d.forces.fy, d.forces.mz], [0.0; 3]);
                    lifted += 1;
                    continue;
                }
                let h = hertz_relative(wc.curvature[0], wc.curvature[1], l.effective_modulus, n)
                    .unwrap();
                worst_ab = worst_ab
                    .max((d.semi_axes[0] - h.a).abs() / h.a)
                    .max((d.semi_axes[1] - h.b).abs() / h.b);
                let k = kalker_coefficients(h.a / h.b, l.material.poisson_ratio).unwrap();
                let (g, s) = (l.material.shear_modulus, h.a * h.b);
                let f = freightdyn_contact::creep::CreepCoefficients {
                    f11: g * s * k.c11,
                    f22: g * s * k.c22,
                    f23: g * s * s.sqrt() * k.c23,
                    f33: g * s * s * k.c33,
                    kalker: k,
                };
                let old = match &l.creep_law {
                    ResolvedCreepLaw::Fastsim(grid) => {
                        let mut inp = FastsimInput::new(h.a, h.b, n, 0.3, l.material, d.creepage);
                        inp.nx = *grid;
                        inp.ny = *grid;
                        let r = fastsim_totals(&inp).unwrap();
                        freightdyn_contact::creep::CreepForces {
                            fx: r.fx,
                            fy: r.fy,
                            mz: r.mz,
                        }
                    }
                    other => other
                        .forces(&f, [h.a, h.b], n, 0.3, &l.material, &d.creepage)
                        .unwrap(),
                };
                let mun = 0.3 * n;
                let c = (h.a * h.b).sqrt();
                worst_f = worst_f
                    .max((old.fx - d.forces.fx).abs() / mun)
                    .max((old.fy - d.forces.fy).abs() / mun)
                    .max((old.mz - d.forces.mz).abs() / (mun * c));
            }
        }
        eprintln!(
            "{:?}: semi-axes vs fresh Hertz {worst_ab:e} relative, forces vs the old path \
             {worst_f:e} of mu N ({lifted} lifted wheels of 800)",
            l.creep_law
        );
        assert!(lifted < 100, "{lifted} lifted wheels");
        assert!(worst_ab < 1e-9, "semi-axes: {worst_ab:e}");
        assert!(worst_f < 1e-9, "forces: {worst_f:e}");
    }
}

#[test]
fn wheel_ellipse_scales_with_the_cube_root_of_its_load() {
    // At one pose the wheel's curvatures are fixed; with the axle load scaled by s every normal
    // force scales by s (rigid statics) and each ellipse by s^{1/3} exactly (Hertz), while the
    // element's and a fresh solve's semi-axes agree to 1e-9.
    let (l1, _) = profile_element(CreepLaw::Fastsim { grid: 10 });
    let mut l2 = l1.clone();
    let s = 1.7;
    l2.axle_load *= s;
    let mut o1 = WheelsetForces::default();
    let mut o2 = WheelsetForces::default();
    let st = WheelsetState {
        y: 2.3e-3,
        ..WheelsetState::default()
    };
    l1.forces(&st, V, &TrackInputs::default(), &mut o1).unwrap();
    l2.forces(&st, V, &TrackInputs::default(), &mut o2).unwrap();
    for (a, b) in [(o1.right, o2.right), (o1.left, o2.left)] {
        assert!((b.normal_force / a.normal_force - s).abs() < 1e-12);
        for (sb, sa) in b.semi_axes.iter().zip(a.semi_axes) {
            let ratio = sb / sa;
            assert!((ratio - s.cbrt()).abs() < 1e-9 * s.cbrt(), "{ratio}");
        }
    }
}

#[test]
fn table_rows_are_found_as_by_bisection() {
    // The segment guessed from the mean spacing against partition_point, on a uniform grid (the
    // geometry tables of the C ABI) and an uneven one, at nodes, between them and at the ends;
    // the fraction from the segment's 1/width within 2 ulp of 1 of the division's.
    use super::geometry::TableRows;
    let uniform: Vec<f64> = (0..97).map(|k| -0.012 + 2.5e-4 * k as f64).collect();
    let uneven: Vec<f64> = (0..40).map(|k| (k as f64 / 39.0).powi(3) - 0.3).collect();
    for y in [&uniform, &uneven] {
        let n = y.len();
        let zero = vec![0.0; n];
        let table = TableRows::new(&ConstraintFunctions {
            y: y.clone(),
            delta_r: zero.clone(),
            contact_angle_difference: zero.clone(),
            roll: zero.clone(),
            lateral_force: zero,
            right: None,
            left: None,
        });
        let mut xs: Vec<f64> = y.clone();
        xs.extend(y.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        xs.extend(y.windows(2).map(|w| w[0] + 1e-3 * (w[1] - w[0])));
        xs.extend(y.windows(2).map(|w| w[1] - 1e-3 * (w[1] - w[0])));
        for x in xs {
            let k = table.segment(x).unwrap();
            let want = y.partition_point(|&v| v <= x).clamp(1, n - 1);
            assert_eq!(k + 1, want, "{x}");
            let t = table.fraction(k, x);
            let t0 = (x - y[k]) / (y[k + 1] - y[k]);
            assert!((t - t0).abs() <= 2.0 * f64::EPSILON, "{x}: {t} vs {t0}");
            if x.to_bits() == y[k].to_bits() {
                assert_eq!(t.to_bits(), 0.0f64.to_bits());
            }
        }
        assert!(table.segment(y[0] - 1e-9).is_err() && table.segment(y[n - 1] + 1e-9).is_err());
        assert!(table.segment(f64::NAN).is_err());
    }
}

#[test]
fn row_sines_and_cosines_equal_libm() {
    // The angle-addition path of the tabulated contact angle (a row's sin and cos and a series in
    // the increment u) against libm's sin_cos of the interpolated angle a + u: the difference is
    // the rounding of a + u (at most half an ulp of the angle) plus a few roundings, asserted
    // within 4e-16 absolute for angles up to 1.4 rad and increments up to 0.3 rad (the larger
    // ones take libm itself); exact at u = 0.
    use super::geometry::sin_cos_from;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut worst: f64 = 0.0;
    for i in 0..20_000 {
        let a = 1.1 * uniform();
        let u = if i % 2 == 0 { 0.125 } else { 0.3 } * uniform();
        let angle = a + u;
        let (s, c) = sin_cos_from(a.sin_cos(), angle, u);
        let (s0, c0) = angle.sin_cos();
        worst = worst.max((s - s0).abs()).max((c - c0).abs());
        let (sa, ca) = sin_cos_from(a.sin_cos(), a, 0.0);
        assert_eq!(
            (sa.to_bits(), ca.to_bits()),
            (a.sin().to_bits(), a.cos().to_bits())
        );
    }
    assert!(worst <= 4e-16, "largest difference {worst:e}");
}

#[test]
fn generalised_forces_equal_the_detailed_evaluation_bit_for_bit() {
    // The right-hand-side path (no details) and the detailed one are the same code: the same
    // generalised forces to the bit, on a profile table with flange contact, on and off rows,
    // with track inputs.
    let (l, _) = profile_element(CreepLaw::ShenHedrickElkins);
    let mut out = WheelsetForces::default();
    for i in 0..200 {
        let x = i as f64 / 200.0;
        let state = WheelsetState {
            y: -9e-3 + 18e-3 * x,
            yaw: 1e-3 * (7.0 * x).sin(),
            torsion: 0.0,
            lateral_rate: 0.03 * (3.0 * x).cos(),
            yaw_rate: 0.02 * (5.0 * x).sin(),
            torsion_rate: 0.0,
        };
        let inputs = TrackInputs {
            alignment: 1e-3 * (11.0 * x).sin(),
            alignment_rate: 0.01,
            cross_level: if i % 3 == 0 { 0.0 } else { 2e-3 },
            gauge: if i % 2 == 0 { 0.0 } else { 1e-3 },
        };
        l.forces(&state, V, &inputs, &mut out).unwrap();
        let g = l.generalised_forces(&state, V, &inputs).unwrap();
        assert_eq!(
            g.map(f64::to_bits),
            out.generalised.map(f64::to_bits),
            "{state:?}"
        );
    }
}

#[test]
fn table_pose_equals_the_columns_interpolated_directly() {
    // The prepared table (segment records, 1/width, the rows' sines and cosines, the left wheel
    // mirrored from the right one) against the columns interpolated here from the rows by
    // bisection and division, with libm's sine and cosine of the interpolated angle: per-wheel
    // and difference tables of the CONE_1_20 profile, with and without a gauge input, on rows,
    // between them and at the ends. Asserted within 1e-15 of each quantity's scale (a few
    // roundings: the fraction from 1/width, the angle series).
    let t = profile_table();
    let w = 1.4e5;
    let r0 = t.states[t.len() / 2].right.radius;
    for per_wheel in [true, false] {
        let g = ConstraintFunctions::from_table(&t, w, per_wheel);
        let c = WheelRailContact {
            axle_load: Some(w),
            ..WheelRailContact::default()
        };
        let p = WheelRailParams {
            rolling_radius: r0,
            ..tabulated(&params())
        };
        let l = law(p, Some(g.clone()), Some(c));
        let y = &g.y;
        let n = y.len();
        let interp = |f: &[f64], x: f64| {
            let k = y.partition_point(|&v| v <= x).clamp(1, n - 1);
            let s = (x - y[k - 1]) / (y[k] - y[k - 1]);
            f[k - 1] + s * (f[k] - f[k - 1])
        };
        let mut worst = [0.0f64; 4];
        let mut seen = 0;
        for i in 0..=400 {
            let x = y[0] + (y[n - 1] - y[0]) * i as f64 / 400.0;
            for gauge in [0.0, 3e-4] {
                let (yr, yl) = (x - 0.5 * gauge, x + 0.5 * gauge);
                if yr < y[0] || yl > y[n - 1] {
                    continue;
                }
                seen += 1;
                let pose = l.pose(yr, yl, x).unwrap();
                for (wheel, yw, s) in [(&pose.wheels[0], yr, 1.0), (&pose.wheels[1], yl, -1.0)] {
                    let (r, delta, e, h) = match (&g.right, &g.left) {
                        (Some(wr), Some(wl)) => {
                            let c = if s > 0.0 { wr } else { wl };
                            (
                                interp(&c.rolling_radius, yw),
                                interp(&c.contact_angle, yw),
                                interp(&c.contact_lateral, yw),
                                interp(&c.contact_vertical, yw),
                            )
                        }
                        _ => {
                            let r = r0 + 0.5 * s * interp(&g.delta_r, yw);
                            let d = 0.5 * s * interp(&g.contact_angle_difference, yw);
                            (r, d, s * p.contact_half_spacing, r)
                        }
                    };
                    let (sd, cd) = delta.sin_cos();
                    worst[0] = worst[0].max(
                        ((wheel.rolling_radius - r).abs()).max((wheel.vertical_arm - h).abs()) / r0,
                    );
                    worst[1] = worst[1].max((wheel.lateral_arm - e).abs() / 0.75);
                    worst[2] = worst[2].max(
                        (wheel.contact_angle - delta)
                            .abs()
                            .max((wheel.sin_cos.0 - sd).abs())
                            .max((wheel.sin_cos.1 - cd).abs()),
                    );
                }
                if !per_wheel {
                    let f = 0.5 * (interp(&g.lateral_force, yr) + interp(&g.lateral_force, yl));
                    worst[3] = worst[3].max((pose.lateral_force - f).abs() / w);
                } else {
                    assert!(
                        pose.lateral_force.is_nan(),
                        "statics give the lateral force"
                    );
                }
            }
        }
        assert!(seen > 700);
        for (what, e) in ["radius", "arm", "angle", "force"].iter().zip(worst) {
            assert!(e <= 1e-15, "per_wheel {per_wheel}: {what} {e:e}");
        }
    }
}

#[test]
fn wheel_loads_and_generalised_forces_equal_the_details_bit_for_bit() {
    // The three outputs (generalised forces alone, vertical force and L/V, every detail) are one
    // evaluation: the same bits for the linear, Vermeulen–Johnson and Shen–Hedrick–Elkins laws
    // (the first two evaluated inline, the last through the creep-law dispatch), on per-wheel
    // and difference tables, with and without gauge and cross-level inputs.
    let t = profile_table();
    let w = 1.4e5;
    for per_wheel in [true, false] {
        for kind in [
            CreepLaw::Linear,
            CreepLaw::VermeulenJohnson,
            CreepLaw::ShenHedrickElkins,
        ] {
            let mut p = WheelRailParams {
                rolling_radius: t.states[t.len() / 2].right.radius,
                ..tabulated(&params())
            };
            if matches!(kind, CreepLaw::VermeulenJohnson) {
                p.creep.f23 = 0.0;
                p.creep.f33 = 0.0;
            }
            let l = law(
                p,
                Some(ConstraintFunctions::from_table(&t, w, per_wheel)),
                Some(saturating(kind)),
            );
            let mut out = WheelsetForces::default();
            let mut loads = WheelLoads::default();
            let mut finite = 0;
            for i in 0..120 {
                let x = i as f64 / 120.0;
                let state = WheelsetState {
                    y: -9e-3 + 18e-3 * x,
                    yaw: 1e-3 * (7.0 * x).sin(),
                    torsion: 0.0,
                    lateral_rate: 0.03 * (3.0 * x).cos(),
                    yaw_rate: 0.02 * (5.0 * x).sin(),
                    torsion_rate: 0.01 * x,
                };
                let inputs = TrackInputs {
                    alignment: 1e-3 * (11.0 * x).sin(),
                    alignment_rate: 0.01,
                    cross_level: if i % 3 == 0 { 0.0 } else { 2e-3 },
                    gauge: if i % 2 == 0 { 0.0 } else { 1e-3 },
                };
                l.forces(&state, V, &inputs, &mut out).unwrap();
                l.wheel_loads(&state, V, &inputs, &mut loads).unwrap();
                let g = l.generalised_forces(&state, V, &inputs).unwrap();
                // The prepared-speed entry points a simulator calls: the same bits.
                let rs = l.rolling_speed(V).unwrap();
                let g_at = l.generalised_forces_at(&state, &rs, &inputs).unwrap();
                let mut out_at = WheelsetForces::default();
                l.forces_at(&state, &rs, &inputs, &mut out_at).unwrap();
                // Loads written into a buffer holding other numbers: only its generalised
                // forces, vertical forces and L/V change.
                let mut into = WheelsetForces::default();
                into.right.rolling_radius = 7.0;
                into.left.contact_angle = 8.0;
                l.wheel_loads_into(&state, &rs, &inputs, &mut into).unwrap();
                let bits = |v: [f64; 3]| v.map(f64::to_bits);
                assert_eq!(bits(g), bits(out.generalised), "{state:?}");
                assert_eq!(bits(loads.generalised), bits(out.generalised));
                assert_eq!(bits(g_at), bits(out.generalised));
                assert_eq!(bits(into.generalised), bits(out.generalised));
                assert_eq!(format!("{out_at:?}"), format!("{out:?}"));
                assert_eq!(
                    (into.right.rolling_radius, into.left.contact_angle),
                    (7.0, 8.0)
                );
                for (k, d) in [&out.right, &out.left].into_iter().enumerate() {
                    finite += usize::from(d.vertical_force.is_finite() && d.l_over_v.is_finite());
                    assert_eq!(
                        loads.vertical_force[k].to_bits(),
                        d.vertical_force.to_bits()
                    );
                    assert_eq!(loads.l_over_v[k].to_bits(), d.l_over_v.to_bits());
                    let i = if k == 0 { &into.right } else { &into.left };
                    assert_eq!(i.vertical_force.to_bits(), d.vertical_force.to_bits());
                    assert_eq!(i.l_over_v.to_bits(), d.l_over_v.to_bits());
                }
            }
            // Most wheels keep their load (a lifted wheel's L/V is not finite).
            assert!(finite >= 200, "{finite} of 240");
        }
    }
}
