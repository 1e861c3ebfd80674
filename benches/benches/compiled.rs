//! A compiled model reused across calls against recompiling it for each call (the way every
//! Python call worked before the compiled-model handle: the description sent as JSON, parsed and
//! compiled again). Two calls of different cost: a critical-speed search (1–60 m/s, step 1 m/s,
//! to 0.01 m/s) and the rightmost eigenvalue at one speed, on the 23-DOF L&N hopper; and the
//! linearisation alone (every element's gains or describing functions, once per sweep).

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::analysis::linear::Linearization;
use freightdyn_core::model::Model;
use std::hint::black_box;

fn bench_compiled(c: &mut Criterion) {
    let description = freightdyn_core::model::vehicles::vehicle("ln-hopper", 6, "23dof")
        .expect("benchmark model");
    let json = description.to_json().expect("JSON");
    let compiled = description.compile().expect("compiled");
    let lin = Linearization::default();
    let mut g = c.benchmark_group("compiled");
    g.sample_size(20);
    g.bench_function("23dof_critical_speed_reused", |b| {
        b.iter(|| compiled.critical_speed(&lin, black_box(1.0), 60.0, 1.0, 0.01))
    });
    g.bench_function("23dof_critical_speed_recompiled", |b| {
        b.iter(|| {
            Model::from_json(black_box(&json))
                .and_then(|m| m.compile())
                .and_then(|m| m.critical_speed(&lin, 1.0, 60.0, 1.0, 0.01))
        })
    });
    g.bench_function("23dof_linearise", |b| {
        b.iter(|| compiled.linearise(black_box(&lin)))
    });
    g.bench_function("23dof_rightmost_reused", |b| {
        b.iter(|| compiled.rightmost_eigenvalue(black_box(20.0), &lin))
    });
    g.bench_function("23dof_rightmost_recompiled", |b| {
        b.iter(|| {
            Model::from_json(black_box(&json))
                .and_then(|m| m.compile())
                .and_then(|m| m.rightmost_eigenvalue(20.0, &lin))
        })
    });
    g.finish();
}

criterion_group!(benches, bench_compiled);
criterion_main!(benches);
