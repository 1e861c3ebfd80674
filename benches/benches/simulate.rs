//! Nonlinear time-domain runs (issue 15): the L&N hopper (configuration 6) with its friction
//! elements (wedges, warp, roll, centerplate: Jenkins sliders with their stick stiffnesses) and tabulated wheel/rail geometry, one second of
//! simulated time at dt = 1e-4 s (RK4 with event location, every 10th step recorded), as 9, 17 and
//! 23 DOF, from a 3 mm lateral disturbance of the front truck at 20 m/s; the 9 DOF case also with
//! the semi-implicit Euler method (one force evaluation per step) and the adaptive Dormand–Prince
//! (rtol 1e-6, atol 1e-9, recorded every 1 ms); the 5 DOF half car with rigid sliders (its Coulomb
//! elements' stick stiffnesses removed: stick/slip by located events), RK4 with events and
//! semi-implicit Euler; and a batch of four such 9-DOF runs on one thread against two threads.
//! The real-time factor is 1 s over the time per iteration. The runs' stability-limit check (the
//! centred linearisation, the joints stuck and every flange-contact segment of the tables: a fixed
//! cost per run, not per simulated second) is left out of the timed runs and timed on its own
//! (`9dof_step_check`, `17dof_step_check`, `23dof_step_check`).

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::analysis::run::{
    simulate, simulate_batch, stable_step, BatchJob, Disturbance, RunMethod, RunSpec,
};
use freightdyn_core::integrate::Method;
use freightdyn_core::model::compile::CompiledModel;
use freightdyn_core::model::vehicles::vehicle;
use freightdyn_core::model::Element;
use freightdyn_core::CancelToken;
use std::hint::black_box;

fn spec(model: &CompiledModel, speed: f64) -> RunSpec {
    let mut s = RunSpec::new(speed, 1.0, 1e-4);
    s.decimation = 10;
    s.check_stability = false;
    let dof = model
        .dof_names
        .iter()
        .position(|d| d == "front_truck.lateral" || d == "truck.lateral")
        .expect("front truck");
    s.disturbances.push(Disturbance {
        dof,
        displacement: 3e-3,
        velocity: 0.0,
    });
    s
}

fn bench_simulate(c: &mut Criterion) {
    let cancel = CancelToken::new();
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    for dofs in ["9dof", "17dof", "23dof"] {
        let model = vehicle("ln-hopper", 6, dofs)
            .and_then(|m| m.compile())
            .expect("benchmark model");
        let s = spec(&model, 20.0);
        let r = simulate(&model, &s, &cancel, None).expect("runs");
        assert!(r.stopped_by.is_none(), "{:?}", r.stopped_by);
        g.bench_function(format!("{dofs}_1s_dt1e-4"), |b| {
            b.iter(|| simulate(&model, black_box(&s), &cancel, None))
        });
        g.bench_function(format!("{dofs}_step_check"), |b| {
            b.iter(|| stable_step(&model, black_box(20.0), Method::Rk4Events))
        });
    }
    let model = vehicle("ln-hopper", 6, "9dof")
        .and_then(|m| m.compile())
        .expect("benchmark model");
    for (name, method) in [
        ("sie", RunMethod::SemiImplicitEuler),
        ("dopri5", RunMethod::DormandPrince),
    ] {
        let mut s = spec(&model, 20.0);
        s.method = method;
        let r = simulate(&model, &s, &cancel, None).expect("runs");
        assert!(r.stopped_by.is_none(), "{:?}", r.stopped_by);
        g.bench_function(format!("9dof_1s_dt1e-4_{name}"), |b| {
            b.iter(|| simulate(&model, black_box(&s), &cancel, None))
        });
    }
    // Rigid sliders (issue 15's simperf): the 5 DOF half car with every Coulomb friction element's
    // stick stiffness removed, so its wedges and warp stick and slip by located events.
    let mut half = vehicle("ln-hopper", 6, "5dof").expect("benchmark model");
    for e in &mut half.elements {
        if let Element::CoulombFriction {
            stick_stiffness, ..
        } = e
        {
            *stick_stiffness = None;
        }
    }
    let half = half.compile().expect("benchmark model");
    for (name, method) in [
        ("", RunMethod::Rk4Events),
        ("_sie", RunMethod::SemiImplicitEuler),
    ] {
        let mut s = spec(&half, 20.0);
        s.method = method;
        let r = simulate(&half, &s, &cancel, None).expect("runs");
        assert!(r.stopped_by.is_none(), "{:?}", r.stopped_by);
        g.bench_function(format!("5dof_rigid_1s_dt1e-4{name}"), |b| {
            b.iter(|| simulate(&half, black_box(&s), &cancel, None))
        });
    }
    let jobs: Vec<BatchJob<'_>> = [14.0, 17.0, 20.0, 23.0]
        .iter()
        .map(|&v| BatchJob {
            model: &model,
            spec: spec(&model, v),
        })
        .collect();
    for threads in [1, 2] {
        g.bench_function(format!("9dof_batch4_threads{threads}"), |b| {
            b.iter(|| simulate_batch(black_box(&jobs), threads, &cancel, None))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_simulate);
criterion_main!(benches);
