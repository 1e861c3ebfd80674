//! Eigen analysis of the 23-DOF freight car at 1000 speeds and a critical-speed search to 0.01 m/s.
//!
//! The model is the 23-DOF L&N hopper in configuration 6, built by the core's vehicle builders
//! (`freightdyn_core::model::vehicles`), the same that Python uses.

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::analysis::linear::Linearization;
use freightdyn_core::model::vehicles::vehicle;
use std::hint::black_box;

fn model() -> freightdyn_core::model::compile::CompiledModel {
    vehicle("ln-hopper", 6, "23dof")
        .and_then(|m| m.compile())
        .expect("benchmark model")
}

fn bench_modal(c: &mut Criterion) {
    let m = model();
    let lin = Linearization::default();
    let speeds: Vec<f64> = (0..1000).map(|i| 1.0 + 59.0 * i as f64 / 999.0).collect();
    let mut g = c.benchmark_group("modal");
    g.sample_size(10);
    g.bench_function("23dof_1000_speeds_eigen", |b| {
        b.iter(|| m.modes(black_box(&speeds), &lin, None))
    });
    g.bench_function("23dof_1000_speeds_eigen_1thread", |b| {
        b.iter(|| m.modes_parallel(black_box(&speeds), &lin, None, 1))
    });
    g.bench_function("23dof_1000_speeds_eigen_tracked", |b| {
        b.iter(|| m.modes(black_box(&speeds), &lin, None).map(|x| x.tracked()))
    });
    g.bench_function("23dof_critical_speed_0.01", |b| {
        b.iter(|| m.critical_speed(&lin, black_box(1.0), 60.0, 1.0, 0.01))
    });
    g.finish();
}

criterion_group!(benches, bench_modal);
criterion_main!(benches);
