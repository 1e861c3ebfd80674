//! Transfer functions of the 23-DOF L&N hopper (configuration 6, 40 mph) to all three lateral
//! track inputs (alignment, cross-level, gauge) at every wheelset with its delay, to every DOF,
//! at 2000 frequencies 0.05–20 Hz (issue 16: goal under 50 ms on one core). The system is
//! linearised once outside the timed loop (its cost is the compiled-model bench's).

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::analysis::linear::Linearization;
use freightdyn_core::analysis::response::{ForcedSystem, TrackInput};
use std::hint::black_box;

fn bench_response(c: &mut Criterion) {
    let model = freightdyn_core::model::vehicles::vehicle("ln-hopper", 6, "23dof")
        .and_then(|m| m.compile())
        .expect("benchmark model");
    let sys = ForcedSystem::new(
        &model,
        &Linearization::default(),
        40.0 * 0.44704,
        &[
            TrackInput::Alignment,
            TrackInput::CrossLevel,
            TrackInput::Gauge,
        ],
        &[],
        &[],
    )
    .expect("forced system");
    let omega: Vec<f64> = (0..2000)
        .map(|i| 2.0 * std::f64::consts::PI * (0.05 + (20.0 - 0.05) * i as f64 / 1999.0))
        .collect();
    let mut g = c.benchmark_group("response");
    g.sample_size(20);
    g.bench_function("23dof_3inputs_2000freq", |b| {
        b.iter(|| sys.transfer(black_box(&omega)).expect("transfer"))
    });
    g.finish();
}

criterion_group!(benches, bench_response);
criterion_main!(benches);
