//! Synthesis of 100 km of one track irregularity channel at 0.25 m (400 000 samples), FRA class 4
//! alignment over 1.524–304.8 m: by inverse FFT on the grid (goal of issue 11: under 0.5 s), by a
//! direct sum of 1000 jittered cosines, and the FFT alone.

use criterion::{criterion_group, criterion_main, Criterion};
use freightdyn_core::track::fft::Fft;
use freightdyn_core::track::spectrum::{Channel, ChannelSpectrum};
use freightdyn_core::track::synth::{synthesize, Method, Synthesis};
use freightdyn_core::CancelToken;
use std::f64::consts::PI;
use std::hint::black_box;

fn settings(method: Method, components: Option<usize>) -> Synthesis {
    Synthesis {
        length: 100_000.0,
        step: 0.25,
        omega_min: 2.0 * PI / 304.8,
        omega_max: 2.0 * PI / 1.524,
        method,
        seed: 1,
        components,
        correlation: None,
    }
}

fn bench_track(c: &mut Criterion) {
    let sp = [ChannelSpectrum::fra(4, Channel::Alignment).expect("spectrum")];
    let cancel = CancelToken::new();
    let mut g = c.benchmark_group("track");
    g.sample_size(10);
    g.bench_function("synthesize_100km_0.25m_ifft", |b| {
        let s = settings(Method::Ifft, None);
        b.iter(|| synthesize(black_box(&sp), &s, &cancel).expect("synthesis"))
    });
    g.bench_function("synthesize_100km_0.25m_cosines_1000", |b| {
        let s = settings(Method::Cosines, Some(1000));
        b.iter(|| synthesize(black_box(&sp), &s, &cancel).expect("synthesis"))
    });
    g.bench_function("fft_524288", |b| {
        let plan = Fft::new(1 << 19).expect("plan");
        let mut data = vec![(0.0, 0.0); 1 << 19];
        data[3] = (1.0, 0.0);
        b.iter(|| plan.process(black_box(&mut data), true).expect("fft"))
    });
    g.finish();
}

criterion_group!(benches, bench_track);
criterion_main!(benches);
