//! Tests of the Dormand–Prince integrator against closed forms, Den Hartog's exact friction
//! solution and the fixed-step methods.

// Exact comparisons are intended where a value is copied or must be reproduced bit for bit.
#![allow(clippy::float_cmp)]

use super::*;
use crate::analysis::simulate::{Drive, DriveShape, ModelSystem};
use crate::integrate::{Discard, FixedStep, Integrator, Method};
use crate::model::Model;
use crate::testsystems::den_hartog::den_hartog;
use crate::testsystems::oscillator::{Case, FrictionModel, V, X};
use std::f64::consts::PI;

/// ẏ = (y₁, −y₀): the harmonic oscillator, exact (cos t, −sin t) from (1, 0).
struct Harmonic;
impl SwitchedSystem for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        d[1] = -y[0];
    }
}

/// ẏ = −λ·y, exact e^{−λt}.
struct Decay(f64);
impl SwitchedSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = -self.0 * y[0];
    }
}

fn run_to<S: SwitchedSystem>(
    sys: &mut S,
    y: &mut [f64],
    t_end: f64,
    settings: AdaptiveSettings,
) -> AdaptiveStats {
    let mut it = DormandPrince::new(settings, sys).unwrap();
    it.run(sys, 0.0, y, t_end, &CancelToken::new(), &mut Discard)
        .unwrap()
}

fn tol(rtol: f64) -> AdaptiveSettings {
    AdaptiveSettings::new(rtol, rtol).unwrap()
}

#[test]
fn harmonic_oscillator_error_follows_the_tolerance() {
    // Global error over 10 periods at rtol = atol = 1e-4 … 1e-10: below 100·tol at each, and
    // falling with the tolerance (a factor 100 in tol gives at least 30 in the error; a
    // fifth-order pair with local error ∝ tol gives tol^(4/5)·… ≈ 40).
    let t_end = 20.0 * PI;
    let mut last = f64::INFINITY;
    for k in [4, 6, 8, 10] {
        let r = 10f64.powi(-k);
        let mut y = [1.0, 0.0];
        let stats = run_to(&mut Harmonic, &mut y, t_end, tol(r));
        let err = (y[0] - t_end.cos()).hypot(y[1] + t_end.sin());
        println!(
            "harmonic tol {r:e}: error {err:.2e}, steps {}, rejected {}, f {}",
            stats.run.steps, stats.rejected, stats.rhs_evaluations
        );
        assert!(err < 100.0 * r, "tol {r}: error {err}");
        assert!(last / err > 30.0, "tol {r}: error {err} after {last}");
        assert!(stats.run.steps > 0 && stats.rhs_evaluations >= 6 * stats.run.steps);
        last = err;
    }
}

#[test]
fn exponential_decay_relative_error_and_step_count() {
    // y = e^{−t} to t = 20 (y falls by 2e-9): relative error at the end below 50·rtol with
    // atol far below y; steps grow like tol^(−1/5).
    let mut counts = Vec::new();
    for r in [1e-6, 1e-9] {
        let mut y = [1.0];
        let settings = AdaptiveSettings::new(r, 1e-20).unwrap();
        let stats = run_to(&mut Decay(1.0), &mut y, 20.0, settings);
        let exact = (-20f64).exp();
        let rel = (y[0] - exact).abs() / exact;
        println!(
            "decay rtol {r:e}: relative error {rel:.2e}, steps {}",
            stats.run.steps
        );
        assert!(rel < 50.0 * r, "rtol {r}: relative error {rel}");
        counts.push(stats.run.steps as f64);
    }
    // 1000^(1/5) ≈ 4.0.
    let growth = counts[1] / counts[0];
    assert!((3.0..5.5).contains(&growth), "step growth {growth}");
}

#[test]
fn dense_output_is_fourth_order_and_matches_the_step_ends() {
    // One step of length h on y' = −y (first step forced, tolerances loose so it is accepted):
    // the interpolant at θ = 0 and 1 is the step's start and end to round-off, and its error at
    // θ = 0.4 is a local error O(h⁵): halving h divides it by about 32.
    let err_at = |h: f64| {
        let mut sys = Decay(1.0);
        let mut settings = AdaptiveSettings::new(1.0, 1.0).unwrap();
        settings.first_step = Some(h);
        let mut it = DormandPrince::new(settings, &sys).unwrap();
        let mut y = [1.0];
        let stats = it
            .run(&mut sys, 0.0, &mut y, h, &CancelToken::new(), &mut Discard)
            .unwrap();
        assert_eq!((stats.run.steps, stats.rejected), (1, 0));
        let mut out = [0.0];
        it.dense_at(0.0, &mut out);
        assert_eq!(out[0], 1.0);
        it.dense_at(1.0, &mut out);
        assert!((out[0] - y[0]).abs() <= 4.0 * f64::EPSILON);
        it.dense_at(0.4, &mut out);
        (out[0] - (-0.4 * h).exp()).abs()
    };
    let (e1, e2) = (err_at(0.2), err_at(0.1));
    let ratio = e1 / e2;
    assert!((24.0..40.0).contains(&ratio), "ratio {ratio} ({e1}, {e2})");
}

/// A ball dropped from height 1 onto an elastic floor (event g = y, the velocity reversed).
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
fn events_are_located_on_the_dense_output() {
    // Landings at √2, 3√2, 5√2; the motion is a quadratic, which the order-4 interpolant
    // reproduces exactly, so the event times are exact to the location tolerance (1e-12 s).
    let mut sys = Bounce;
    // Free flight is integrated exactly and the step would grow past whole bounces.
    let mut settings = tol(1e-8);
    settings.max_step = 0.5;
    let mut it = DormandPrince::new(settings, &sys).unwrap();
    let mut y = [1.0, 0.0];
    let mut log = Vec::new();
    let mut obs = |k: Sample, t: f64, y: &[f64], _s: &Bounce| log.push((k, t, y[1]));
    let stats = it
        .run(&mut sys, 0.0, &mut y, 8.0, &CancelToken::new(), &mut obs)
        .unwrap();
    assert_eq!(stats.run.events, 3);
    let events: Vec<_> = log.iter().filter(|s| s.0 == Sample::Event).collect();
    for (i, e) in events.iter().enumerate() {
        let exact = (2 * i + 1) as f64 * 2f64.sqrt();
        println!("bounce {i}: event time error {:.2e} s", e.1 - exact);
        assert!((e.1 - exact).abs() < 1e-11, "event {i} at {}", e.1);
        // Rising after the switch at the landing speed √2.
        assert!((e.2 - 2f64.sqrt()).abs() < 1e-10);
    }
    // Each event is preceded by the Step sample of the cut step at the same time, falling.
    for w in log.windows(2) {
        if w[1].0 == Sample::Event {
            assert_eq!(w[0].0, Sample::Step);
            assert_eq!(w[0].1, w[1].1);
            assert!(w[0].2 < 0.0);
        }
    }
    assert_eq!(log[0].0, Sample::Start);
    assert_eq!(log.last().unwrap().1, 8.0);
    let s = 8.0 - 5.0 * 2f64.sqrt();
    assert!((y[0] - (2f64.sqrt() * s - 0.5 * s * s)).abs() < 1e-10);
}

#[test]
fn den_hartog_non_stop_motion_with_the_rigid_slider() {
    // Den Hartog's exact steady state of the forced oscillator with Coulomb friction (an
    // independent closed form): started on the orbit at the lower turning point, the slider
    // reverses there and the motion reaches +X after half a forcing period and −X after a
    // whole one; the reversals are events located by the integrator.
    for (r, mu) in [(0.5, 0.3), (2.0, 0.5)] {
        let sol = den_hartog(r, mu).unwrap().expect("non-stop case");
        let case = Case::new(FrictionModel::Slider, r, mu);
        let mut sys = case.oscillator().unwrap();
        let omega = r; // ω_n = 1
        let t0 = sol.turning_phase / omega;
        let half = PI / omega;
        let mut it = DormandPrince::new(tol(1e-10), &sys).unwrap();
        let mut y = [-sol.amplitude_ratio, 0.0, 0.0, 0.0, 0.0];
        let mut events = Vec::new();
        let mut obs = |k: Sample, t: f64, _y: &[f64], _s: &_| {
            if k == Sample::Event {
                events.push(t);
            }
        };
        // Half a period beyond two (the transient-free orbit): x = +X.
        let t_end = t0 + 5.0 * half;
        it.run(&mut sys, t0, &mut y, t_end, &CancelToken::new(), &mut obs)
            .unwrap();
        let err = (y[X] - sol.amplitude_ratio).abs();
        println!("den hartog r {r} mu {mu}: amplitude error {err:.2e}");
        assert!(
            err < 1e-7,
            "r {r} mu {mu}: x {} vs X {}",
            y[X],
            sol.amplitude_ratio
        );
        assert!(y[V].abs() < 1e-6);
        // Reversals at every half period (the one at t0 itself is made by the inspection; the
        // one at t_end may or may not be seen by round-off).
        assert!(events.len() == 4 || events.len() == 5, "{events:?}");
        for (i, &te) in events.iter().enumerate() {
            let exact = t0 + (i + 1) as f64 * half;
            println!(
                "den hartog r {r} mu {mu}: reversal {i} time error {:.2e} s",
                te - exact
            );
            assert!((te - exact).abs() < 1e-6, "event {i} at {te} vs {exact}");
        }
    }
}

#[test]
fn slider_with_stops_agrees_with_fixed_step_rk4_events() {
    // Low frequency and high friction: the steady motion has stops (stick phases), so both
    // break-away and sticking events occur. Fixed-step RK4 with event location at 1/4000 of a
    // period (order 4, error ~1e-12) is the reference.
    let (r, mu) = (0.4, 0.6);
    assert!(den_hartog(r, mu).unwrap().is_none(), "a case with stops");
    let case = Case::new(FrictionModel::Slider, r, mu);
    let period = 2.0 * PI / r;
    let steps = 4000 * 3;
    let h = 3.0 * period / steps as f64;
    let mut fixed_sys = case.oscillator().unwrap();
    let mut fixed =
        Integrator::new(FixedStep::new(Method::Rk4Events, h).unwrap(), &fixed_sys).unwrap();
    let mut yf = [0.0; 5];
    let fs = fixed
        .run(
            &mut fixed_sys,
            0.0,
            &mut yf,
            steps,
            &CancelToken::new(),
            &mut Discard,
        )
        .unwrap();
    let mut sys = case.oscillator().unwrap();
    let mut ya = [0.0; 5];
    let stats = run_to(&mut sys, &mut ya, steps as f64 * h, tol(1e-10));
    assert!(
        fs.events >= 6 && stats.run.events == fs.events,
        "{stats:?} {fs:?}"
    );
    let worst = (0..5).fold(0.0f64, |m, i| m.max((ya[i] - yf[i]).abs()));
    println!(
        "slider with stops: {} events, largest state difference {worst:.2e}, f {} vs {}",
        stats.run.events,
        stats.rhs_evaluations,
        4 * steps
    );
    for i in 0..5 {
        assert!(
            (ya[i] - yf[i]).abs() < 1e-7 * yf[i].abs().max(1.0),
            "state {i}: {ya:?} vs {yf:?}"
        );
    }
    // Fewer than a quarter of the fixed-step reference's right-hand sides (4 per step).
    assert!(stats.rhs_evaluations < steps, "{stats:?}");
}

#[test]
fn model_system_with_rigid_slider_agrees_with_rk4_events() {
    let compiled = Model::from_toml(crate::testsystems::wheelset::BENCH_WHEELSET_TOML)
        .unwrap()
        .compile()
        .unwrap();
    let drive = Drive {
        coordinate: vec![(0, 1.0)],
        amplitude: 12.0e3,
        angular_frequency: 2.0 * PI * 3.0,
        shape: DriveShape::Cosine,
    };
    let speed = 20.0;
    let t_end: f64 = 1.0;
    let h = 2e-5;
    let steps = (t_end / h).round() as usize;
    let mut fixed_sys = ModelSystem::new(&compiled, speed, vec![drive.clone()]).unwrap();
    let mut fixed =
        Integrator::new(FixedStep::new(Method::Rk4Events, h).unwrap(), &fixed_sys).unwrap();
    let mut yf = [0.0; 4];
    let fs = fixed
        .run(
            &mut fixed_sys,
            0.0,
            &mut yf,
            steps,
            &CancelToken::new(),
            &mut Discard,
        )
        .unwrap();
    let mut sys = ModelSystem::new(&compiled, speed, vec![drive]).unwrap();
    let mut ya = [0.0; 4];
    let stats = run_to(
        &mut sys,
        &mut ya,
        t_end,
        AdaptiveSettings::new(1e-10, 1e-12).unwrap(),
    );
    assert!(fs.events >= 4, "{fs:?}");
    assert_eq!(stats.run.events, fs.events, "{stats:?} {fs:?}");
    assert_eq!(sys.is_stuck(0), fixed_sys.is_stuck(0));
    let scale = [1e-3, 1e-3, 1e-2, 1e-2];
    println!(
        "slider wheelset: {} events, differences {:?}",
        stats.run.events,
        (0..4).map(|i| (ya[i] - yf[i]).abs()).collect::<Vec<_>>()
    );
    for i in 0..4 {
        assert!(
            (ya[i] - yf[i]).abs() < 1e-6 * scale[i],
            "state {i}: {ya:?} vs {yf:?}"
        );
    }
}

#[test]
fn hopper_9dof_agrees_with_fixed_step_rk4() {
    // The 9 DOF hopper (Jenkins friction elements, centre-plate friction, tabulated wheel/rail
    // geometry) from an initial lateral offset of the car body and trucks: the adaptive method
    // at rtol 1e-9 against RK4 at 1e-5 s over 0.5 s.
    let compiled = crate::model::vehicles::vehicle("ln-hopper", 6, "9dof")
        .unwrap()
        .compile()
        .unwrap();
    let n = compiled.n();
    let speed = 15.0;
    let mut y0 = vec![0.0; 2 * n];
    for (i, name) in compiled.dof_names.iter().enumerate() {
        if name.ends_with(".lateral") {
            y0[i] = 3e-3;
        }
    }
    let t_end: f64 = 0.5;
    let h = 1e-5;
    let steps = (t_end / h).round() as usize;
    let mut fixed_sys = ModelSystem::new(&compiled, speed, Vec::new()).unwrap();
    let mut fixed = Integrator::new(FixedStep::new(Method::Rk4, h).unwrap(), &fixed_sys).unwrap();
    let mut yf = y0.clone();
    fixed
        .run(
            &mut fixed_sys,
            0.0,
            &mut yf,
            steps,
            &CancelToken::new(),
            &mut Discard,
        )
        .unwrap();
    let mut sys = ModelSystem::new(&compiled, speed, Vec::new()).unwrap();
    let mut ya = y0.clone();
    let stats = run_to(
        &mut sys,
        &mut ya,
        t_end,
        AdaptiveSettings::new(1e-9, 1e-12).unwrap(),
    );
    let dmax = yf[..n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let vmax = yf[n..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = (0..2 * n).fold(0.0f64, |m, i| {
        m.max((ya[i] - yf[i]).abs() / if i < n { dmax } else { vmax })
    });
    println!(
        "hopper 9dof: largest relative difference {worst:.2e}, {} steps, {} rejected",
        stats.run.steps, stats.rejected
    );
    for i in 0..2 * n {
        let scale = if i < n { dmax } else { vmax };
        assert!(
            (ya[i] - yf[i]).abs() < 1e-5 * scale,
            "state {i}: {} vs {} (steps {})",
            ya[i],
            yf[i],
            stats.run.steps
        );
    }
}

#[test]
fn bad_settings_and_arguments_are_refused() {
    assert!(AdaptiveSettings::new(0.0, 1e-6).is_err());
    assert!(AdaptiveSettings::new(1e-16, 1e-6).is_err());
    assert!(AdaptiveSettings::new(1e-6, f64::NAN).is_err());
    assert!(AdaptiveSettings::new(1e-6, -1.0).is_err());
    let mut s = tol(1e-6);
    s.first_step = Some(-1.0);
    assert!(matches!(
        DormandPrince::new(s, &Harmonic),
        Err(CoreError::InvalidInput {
            name: "first_step",
            ..
        })
    ));
    let mut it = DormandPrince::new(tol(1e-6), &Harmonic).unwrap();
    let c = CancelToken::new();
    let mut y = [1.0, 0.0];
    assert!(matches!(
        it.run(&mut Harmonic, 0.0, &mut y, 0.0, &c, &mut Discard),
        Err(CoreError::InvalidInput { name: "t_end", .. })
    ));
    let mut short = [1.0];
    assert!(it
        .run(&mut Harmonic, 0.0, &mut short, 1.0, &c, &mut Discard)
        .is_err());
    let mut bad = [f64::NAN, 0.0];
    assert!(it
        .run(&mut Harmonic, 0.0, &mut bad, 1.0, &c, &mut Discard)
        .is_err());
    let mut few = tol(1e-10);
    few.max_steps = 5;
    let mut it = DormandPrince::new(few, &Harmonic).unwrap();
    let r = it.run(&mut Harmonic, 0.0, &mut y, 100.0, &c, &mut Discard);
    assert!(
        matches!(r, Err(CoreError::TooManySteps { steps: 5, .. })),
        "{r:?}"
    );
}

/// ẏ = y²: blows up at t = 1 from y(0) = 1.
struct BlowUp;
impl SwitchedSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[0] * y[0];
    }
}

#[test]
fn a_singularity_ends_in_a_typed_error_with_the_state_kept() {
    let mut y = [1.0];
    let mut it = DormandPrince::new(tol(1e-8), &BlowUp).unwrap();
    let mut last = 0.0;
    let mut obs = |_k: Sample, t: f64, _y: &[f64], _s: &BlowUp| last = t;
    let r = it.run(&mut BlowUp, 0.0, &mut y, 2.0, &CancelToken::new(), &mut obs);
    assert!(
        matches!(
            r,
            Err(CoreError::StepUnderflow { .. })
                | Err(CoreError::NonFinite { .. })
                | Err(CoreError::TooManySteps { .. })
        ),
        "{r:?}"
    );
    // Stopped at the blow-up (to the accuracy the solution has there) with a finite state.
    assert!(
        y[0].is_finite() && y[0] > 1e6 && (last - 1.0f64).abs() < 1e-6,
        "{r:?} y {y:?} last {last}"
    );
}

#[test]
fn cancellation_keeps_the_completed_steps() {
    let mut settings = tol(1e-10);
    settings.chunk_steps = 10;
    let mut it = DormandPrince::new(settings, &Harmonic).unwrap();
    let token = CancelToken::new();
    let t2 = token.clone();
    let mut seen = 0usize;
    let mut last = (0.0, [0.0; 2]);
    let mut obs = |_k: Sample, t: f64, y: &[f64], _s: &Harmonic| {
        seen += 1;
        last = (t, [y[0], y[1]]);
        if seen == 25 {
            t2.cancel();
        }
    };
    let mut y = [1.0, 0.0];
    let r = it.run(&mut Harmonic, 0.0, &mut y, 1000.0, &token, &mut obs);
    // Samples: Start, then one per step; the poll after step 30 sees the cancellation.
    assert_eq!(r, Err(CoreError::Cancelled { completed: 30 }));
    assert_eq!(seen, 31);
    assert_eq!(y, last.1);
    assert!((y[0] - last.0.cos()).abs() < 1e-8);
}

#[test]
fn runs_are_deterministic() {
    let go = || {
        let case = Case::new(FrictionModel::Slider, 0.4, 0.6);
        let mut sys = case.oscillator().unwrap();
        let mut y = [0.0; 5];
        let stats = run_to(&mut sys, &mut y, 40.0, tol(1e-8));
        (y, stats)
    };
    let (a, sa) = go();
    let (b, sb) = go();
    assert_eq!(sa, sb);
    assert!(a.iter().zip(&b).all(|(x, z)| x.to_bits() == z.to_bits()));
}
