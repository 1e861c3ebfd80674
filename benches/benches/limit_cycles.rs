//! Limit cycles: the full quasi-linear curve of the 9-DOF L&N hopper (configuration 6) and the
//! cost per point of the periodic-orbit continuation on the Cooperrider bogie (the freight cars
//! have stick/slip friction, which the shooting refuses).

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::analysis::periodic::{model_branch, PeriodicOptions};
use freightdyn_core::analysis::quasilinear::{limit_cycle_branch, QuasiLinearOptions};
use freightdyn_core::model::vehicles::vehicle;
use std::hint::black_box;

fn bench_limit_cycles(c: &mut Criterion) {
    let car = vehicle("ln-hopper", 6, "9dof")
        .and_then(|m| m.compile())
        .expect("benchmark model");
    let q = QuasiLinearOptions {
        amplitude_min: 5e-4,
        amplitude_max: 0.012,
        amplitude_step: 2.5e-4,
        speed_min: 1.0,
        speed_max: 80.0,
        ..QuasiLinearOptions::default()
    };
    let mut g = c.benchmark_group("limit_cycles");
    g.sample_size(10);
    g.bench_function("9dof_quasilinear_curve", |b| {
        b.iter(|| limit_cycle_branch(black_box(&car), &q, None).map(|b| b.points.len()))
    });
    let bogie = vehicle("cooperrider", 1, "")
        .and_then(|m| m.compile())
        .expect("benchmark model");
    let qb = QuasiLinearOptions {
        amplitude_min: 1e-3,
        amplitude_max: 0.015,
        amplitude_step: 5e-4,
        speed_max: 300.0,
        ..QuasiLinearOptions::default()
    };
    let start = limit_cycle_branch(&bogie, &qb, None)
        .expect("bogie branch")
        .points
        .last()
        .cloned()
        .expect("a point");
    let opts = PeriodicOptions {
        steps_per_period: 1000,
        max_points: 5,
        direction: -1.0,
        ..PeriodicOptions::default()
    };
    g.bench_function("cooperrider_continuation_5_orbits", |b| {
        b.iter(|| {
            model_branch(black_box(&bogie), None, &start, opts.clone(), None)
                .map(|b| b.points.len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench_limit_cycles);
criterion_main!(benches);
