//! Fixed-step stick/slip integration per step: the report's 1-DOF forced oscillator with a
//! slider, and the four-state benchmark wheelset with one lateral slider (see
//! `freightdyn_core::testsystems::wheelset`), through the generic `Integrator`; and, for scale, the
//! same wheelset hand-written for this one system (RK4, and semi-implicit Euler switching at step
//! ends without event location), which is what the generic code is measured against.

use criterion::{criterion_group, Criterion, Throughput};
use freightdyn_core::integrate::{Discard, FixedStep, Integrator, Method, SwitchedSystem};
use freightdyn_core::testsystems::oscillator::{Case, FrictionModel, DIM};
use freightdyn_core::testsystems::wheelset::{BenchWheelset, Forcing, WheelsetParams};
use freightdyn_core::CancelToken;
use std::hint::black_box;

const STEPS: usize = 20_000;
const WHEELSET_STEP: f64 = 2e-4;

fn run<S: SwitchedSystem + Clone>(
    c: &mut Criterion,
    name: &str,
    system: &S,
    method: Method,
    step: f64,
    y0: &[f64],
) {
    let mut group = c.benchmark_group("friction");
    group.throughput(Throughput::Elements(STEPS as u64));
    let mut integrator =
        Integrator::new(FixedStep::new(method, step).expect("valid step"), system).expect("stable");
    let cancel = CancelToken::new();
    let mut y = y0.to_vec();
    group.bench_function(name, |b| {
        b.iter(|| {
            let mut sys = system.clone();
            y.copy_from_slice(y0);
            let stats = integrator
                .run(
                    &mut sys,
                    0.0,
                    black_box(&mut y),
                    STEPS,
                    &cancel,
                    &mut Discard,
                )
                .expect("runs");
            black_box((stats, y[0]))
        })
    });
    group.finish();
}

/// Coefficients of the default benchmark wheelset, as the hand-written loops use them.
struct Coefficients {
    creep_yaw: f64,
    lateral_stiffness: f64,
    lateral_damping: f64,
    inv_mass: f64,
    yaw_from_lateral: f64,
    yaw_from_yaw: f64,
    yaw_from_rate: f64,
    cycles_per_second: f64,
    force: f64,
    breakout: f64,
}

impl Coefficients {
    fn new(p: &WheelsetParams) -> Self {
        let f2 = 2.0 * p.creep_coefficient;
        Self {
            creep_yaw: f2,
            lateral_stiffness: p.lateral_stiffness,
            lateral_damping: f2 / p.speed,
            inv_mass: 1.0 / p.mass,
            yaw_from_lateral: -f2 * p.half_gauge * p.conicity / p.rolling_radius / p.yaw_inertia,
            yaw_from_yaw: -p.yaw_stiffness / p.yaw_inertia,
            yaw_from_rate: -f2 * p.half_gauge * p.half_gauge / p.speed / p.yaw_inertia,
            cycles_per_second: p.angular_frequency / (2.0 * std::f64::consts::PI),
            force: p.force_amplitude,
            breakout: p.slider.breakout().base_force(),
        }
    }

    #[inline(always)]
    fn drive(&self, t: f64) -> f64 {
        let p = t * self.cycles_per_second;
        let mut frac = p - (p as i64) as f64;
        if frac < 0.0 {
            frac += 1.0;
        }
        self.force * (4.0 * (frac - 0.5).abs() - 1.0)
    }

    /// Derivatives of \[y, ψ, ẏ, ψ̇\] with slider state `s` (0 stuck, ±1 slipping).
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 4], s: f64) -> [f64; 4] {
        let yaw =
            self.yaw_from_lateral * y[0] + self.yaw_from_yaw * y[1] + self.yaw_from_rate * y[3];
        if s == 0.0 {
            return [0.0, y[3], 0.0, yaw];
        }
        let rest = self.creep_yaw * y[1] - self.lateral_stiffness * y[0] + self.drive(t);
        let acc = (rest - self.lateral_damping * y[2] - s * self.breakout) * self.inv_mass;
        [y[2], y[3], acc, yaw]
    }

    /// Switch at a step end by inspection; returns the new state.
    #[inline(always)]
    fn inspect(&self, t: f64, y: &mut [f64; 4], s: f64) -> f64 {
        let rest = self.creep_yaw * y[1] - self.lateral_stiffness * y[0] + self.drive(t);
        if s == 0.0 {
            if rest.abs() > self.breakout {
                return rest.signum();
            }
            return 0.0;
        }
        if s * y[2] < 0.0 {
            if rest.abs() <= self.breakout {
                y[2] = 0.0;
                return 0.0;
            }
            return -s;
        }
        s
    }
}

fn hand_written_rk4(k: &Coefficients) -> ([f64; 4], f64) {
    let h = WHEELSET_STEP;
    let (mut y, mut s) = ([0.0f64; 4], 0.0);
    for i in 0..STEPS {
        let t = i as f64 * h;
        let k1 = k.rhs(t, &y, s);
        let st: [f64; 4] = std::array::from_fn(|j| y[j] + 0.5 * h * k1[j]);
        let k2 = k.rhs(t + 0.5 * h, &st, s);
        let st: [f64; 4] = std::array::from_fn(|j| y[j] + 0.5 * h * k2[j]);
        let k3 = k.rhs(t + 0.5 * h, &st, s);
        let st: [f64; 4] = std::array::from_fn(|j| y[j] + h * k3[j]);
        let k4 = k.rhs(t + h, &st, s);
        y = std::array::from_fn(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]));
        s = k.inspect(t + h, &mut y, s);
    }
    (y, s)
}

fn hand_written_sie(k: &Coefficients) -> ([f64; 4], f64) {
    let h = WHEELSET_STEP;
    let (mut y, mut s) = ([0.0f64; 4], 0.0);
    for i in 0..STEPS {
        let t = i as f64 * h;
        let d = k.rhs(t, &y, s);
        y[2] += h * d[2];
        y[3] += h * d[3];
        y[0] += h * y[2];
        y[1] += h * y[3];
        s = k.inspect(t + h, &mut y, s);
    }
    (y, s)
}

fn hand_written(c: &mut Criterion) {
    let k = Coefficients::new(&WheelsetParams::default());
    let mut group = c.benchmark_group("friction");
    group.throughput(Throughput::Elements(STEPS as u64));
    group.bench_function("wheelset_hand_written/rk4", |b| {
        b.iter(|| black_box(hand_written_rk4(black_box(&k))))
    });
    group.bench_function("wheelset_hand_written/semi-implicit-euler", |b| {
        b.iter(|| black_box(hand_written_sie(black_box(&k))))
    });
    group.finish();
}

fn bench_friction(c: &mut Criterion) {
    // Den Hartog's case r = 1.5, F/P = 0.5, 200 steps per forcing period (two events per period).
    let osc = Case::new(FrictionModel::Slider, 1.5, 0.5)
        .oscillator()
        .expect("valid case");
    let h = 2.0 * std::f64::consts::PI / 1.5 / 200.0;
    let y0 = [0.0; DIM];
    for method in [Method::Rk4Events, Method::Rk4, Method::SemiImplicitEuler] {
        let name = format!("oscillator_slider/{}", method.name());
        run(c, &name, &osc, method, h, &y0);
    }
    let w = BenchWheelset::default();
    let y0 = [0.0; 4];
    for method in [Method::Rk4Events, Method::Rk4, Method::SemiImplicitEuler] {
        let name = format!("wheelset_slider_triangle/{}", method.name());
        run(c, &name, &w, method, WHEELSET_STEP, &y0);
    }
    let wc = BenchWheelset::new(&WheelsetParams {
        forcing: Forcing::Cosine,
        ..WheelsetParams::default()
    });
    for method in [Method::Rk4Events, Method::SemiImplicitEuler] {
        let name = format!("wheelset_slider_cosine/{}", method.name());
        run(c, &name, &wc, method, WHEELSET_STEP, &y0);
    }
    hand_written(c);
}

/// The fastest of `repeats` runs of `STEPS` steps, per step \[ns\]: on a machine shared with other
/// jobs the minimum is the closest estimate of the uncontended time (criterion's mean is not).
fn min_per_step(repeats: usize, mut run: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let start = std::time::Instant::now();
        run();
        best = best.min(start.elapsed().as_secs_f64());
    }
    best / STEPS as f64 * 1e9
}

fn generic_min<S: SwitchedSystem + Clone>(system: &S, method: Method, step: f64) -> f64 {
    let mut integrator =
        Integrator::new(FixedStep::new(method, step).expect("valid step"), system).expect("stable");
    let cancel = CancelToken::new();
    let mut y = vec![0.0; system.dim()];
    min_per_step(300, || {
        let mut sys = system.clone();
        y.fill(0.0);
        let stats = integrator
            .run(
                &mut sys,
                0.0,
                black_box(&mut y),
                STEPS,
                &cancel,
                &mut Discard,
            )
            .expect("runs");
        black_box(stats);
    })
}

/// Print the minimum-of-300 time per step of every case (after criterion's own report).
fn minimum_table() {
    let osc = Case::new(FrictionModel::Slider, 1.5, 0.5)
        .oscillator()
        .expect("valid case");
    let h = 2.0 * std::f64::consts::PI / 1.5 / 200.0;
    let w = BenchWheelset::default();
    let wc = BenchWheelset::new(&WheelsetParams {
        forcing: Forcing::Cosine,
        ..WheelsetParams::default()
    });
    println!("minimum over 300 runs of {STEPS} steps, per step:");
    for method in [Method::Rk4Events, Method::Rk4, Method::SemiImplicitEuler] {
        let name = method.name();
        println!(
            "  oscillator_slider/{name}: {:.1} ns",
            generic_min(&osc, method, h)
        );
        let t = generic_min(&w, method, WHEELSET_STEP);
        println!("  wheelset_slider_triangle/{name}: {t:.1} ns");
        let t = generic_min(&wc, method, WHEELSET_STEP);
        println!("  wheelset_slider_cosine/{name}: {t:.1} ns");
    }
    let k = Coefficients::new(&WheelsetParams::default());
    let t = min_per_step(300, || {
        black_box(hand_written_rk4(black_box(&k)));
    });
    println!("  wheelset_hand_written/rk4: {t:.1} ns");
    let t = min_per_step(300, || {
        black_box(hand_written_sie(black_box(&k)));
    });
    println!("  wheelset_hand_written/semi-implicit-euler: {t:.1} ns");
}

criterion_group!(benches, bench_friction);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    minimum_table();
}
