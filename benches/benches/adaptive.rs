//! The Dormand–Prince integrator against fixed-step RK4 on the 9 DOF L&N hopper (configuration 6)
//! through `ModelSystem`, 1 s of motion at 20 m/s from 3 mm lateral offsets of the body and trucks:
//!
//! * `viscous_*`: the viscous variant of `benches/python/simulate_peer.py` (every friction
//!   element a damper c = F/0.1 m/s, tabulated wheel/rail geometry) — the equations the scipy
//!   peer integrates;
//! * `jenkins_*`: the model as built (Jenkins friction elements, centre plates with stick
//!   stiffness).
//!
//! Each iteration integrates the full second; the time per iteration is the time per simulated
//! second (the real-time factor is its inverse).

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::analysis::simulate::ModelSystem;
use freightdyn_core::integrate::{
    AdaptiveSettings, Discard, DormandPrince, FixedStep, Integrator, Method,
};
use freightdyn_core::model::compile::CompiledModel;
use freightdyn_core::model::{Element, Model};
use freightdyn_core::CancelToken;
use std::hint::black_box;

const SPEED: f64 = 20.0;
const DURATION: f64 = 1.0;

/// The model with each friction element replaced by a damper c = F/v_ref, v_ref = 0.1 m/s (rad/s),
/// F the break-out at the static loads (the centre plate's (2/3)·μ·W·R).
fn viscous_variant(mut m: Model) -> Model {
    for e in &mut m.elements {
        let replaced = match e {
            Element::CoulombFriction {
                name,
                deflection,
                break_out,
                load,
                ..
            } => {
                let f = *break_out
                    + load
                        .as_ref()
                        .map_or(0.0, |l| l.friction_coefficient * l.static_load);
                Some((name.clone(), deflection.clone(), f))
            }
            Element::CenterplateFriction {
                name,
                deflection,
                friction_coefficient,
                load,
                radius,
                ..
            } => Some((
                name.clone(),
                deflection.clone(),
                2.0 / 3.0 * *friction_coefficient * *load * *radius,
            )),
            _ => None,
        };
        if let Some((name, deflection, f)) = replaced {
            *e = Element::Damper {
                name,
                deflection,
                damping: f / 0.1,
            };
        }
    }
    m
}

fn initial(compiled: &CompiledModel) -> Vec<f64> {
    let n = compiled.dof_names.len();
    let mut y = vec![0.0; 2 * n];
    for (i, name) in compiled.dof_names.iter().enumerate() {
        if name.ends_with(".lateral") {
            y[i] = 3e-3;
        }
    }
    y
}

fn bench_adaptive(c: &mut Criterion) {
    let built = freightdyn_core::model::vehicles::vehicle("ln-hopper", 6, "9dof").expect("model");
    let cases = [
        (
            "viscous",
            viscous_variant(built.clone()).compile().expect("compiled"),
        ),
        ("jenkins", built.compile().expect("compiled")),
    ];
    let mut g = c.benchmark_group("adaptive");
    g.sample_size(10);
    let cancel = CancelToken::new();
    for (label, compiled) in &cases {
        let y0 = initial(compiled);
        for rtol in [1e-6, 1e-9] {
            g.bench_function(format!("{label}_dopri5_rtol{rtol:e}"), |b| {
                b.iter(|| {
                    let mut sys = ModelSystem::new(compiled, SPEED, Vec::new()).expect("system");
                    let settings = AdaptiveSettings::new(rtol, 1e-3 * rtol).expect("settings");
                    let mut it = DormandPrince::new(settings, &sys).expect("integrator");
                    let mut y = y0.clone();
                    it.run(&mut sys, 0.0, &mut y, DURATION, &cancel, &mut Discard)
                        .expect("runs");
                    black_box(y)
                })
            });
        }
        g.bench_function(format!("{label}_rk4_dt1e-4"), |b| {
            b.iter(|| {
                let mut sys = ModelSystem::new(compiled, SPEED, Vec::new()).expect("system");
                let settings = FixedStep::new(Method::Rk4, 1e-4).expect("settings");
                let mut it = Integrator::new(settings, &sys).expect("integrator");
                let mut y = y0.clone();
                it.run(&mut sys, 0.0, &mut y, 10_000, &cancel, &mut Discard)
                    .expect("runs");
                black_box(y)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_adaptive);
criterion_main!(benches);
