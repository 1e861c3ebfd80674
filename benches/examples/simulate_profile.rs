//! The simulate bench's 9 DOF case once, for profiling (`valgrind --tool=callgrind`): the L&N
//! hopper, configuration 6, from a 3 mm lateral disturbance of the front truck at 20 m/s, dt =
//! 1e-4 s, every 10th step recorded. Arguments: model (`9dof`, `17dof`, `23dof`, `5dof`, ...; a
//! `-rigid` suffix, e.g. `5dof-rigid`, makes every Coulomb friction element — wedges, warp — a
//! rigid slider, its stick stiffness removed; the centerplate keeps its own), simulated duration
//! \[s\] (default 0.1), method name (default `rk4-events`), or `compare` in its place: then every
//! method at dt = 1e-4 s against Dormand–Prince at rtol 1e-11 (largest displacement error on the
//! 1 ms grid over the largest displacement). `benches/simulate_callgrind.sh` counts instructions
//! per step with it. `batch` in place of the method runs the bench's batch (RK4 with events, the
//! first `jobs` of 14, 17, 20, 23, 26, ... m/s) through `simulate_batch`: `simulate_profile 9dof
//! 1.0 batch <threads> <repeats> <jobs>` (defaults 2, 5, 4) prints the wall time of each repeat
//! and the smallest.

use freightdyn_core::analysis::run::RunMethod;
use freightdyn_core::analysis::run::{simulate, simulate_batch, BatchJob, Disturbance, RunSpec};
use freightdyn_core::model::vehicles::vehicle;
use freightdyn_core::model::Element;
use freightdyn_core::CancelToken;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dofs = args.get(1).map_or("9dof", String::as_str);
    let duration: f64 = args
        .get(2)
        .map_or(0.1, |s| s.parse().expect("duration [s]"));
    if args.get(3).map(String::as_str) == Some("compare") {
        compare(dofs, duration);
        return;
    }
    if args.get(3).map(String::as_str) == Some("batch") {
        let arg =
            |i: usize, default: usize| args.get(i).map_or(default, |s| s.parse().expect("a count"));
        batch(dofs, duration, arg(4, 2), arg(5, 5), arg(6, 4));
        return;
    }
    let method = args
        .get(3)
        .map_or(Some(RunMethod::Rk4Events), |s| RunMethod::from_name(s))
        .expect("method name");
    let (model, s) = bench_case(dofs, duration, method);
    let t0 = std::time::Instant::now();
    let r = simulate(&model, &s, &CancelToken::new(), None).expect("runs");
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "{dofs} {}: {} steps, {} events, {} location sub-steps, {} rows, stopped by {:?}; {:.3} s wall, {:.2} µs/step",
        method.name(),
        r.stats.steps,
        r.stats.events,
        r.stats.location_substeps,
        r.rows(),
        r.stopped_by.map(|e| e.message),
        wall,
        wall / r.stats.steps as f64 * 1e6
    );
    let n = r.dofs;
    let last = &r.state[r.state.len() - 2 * n..];
    println!("final state {last:?}");
}

fn bench_case(
    dofs: &str,
    duration: f64,
    method: RunMethod,
) -> (freightdyn_core::model::compile::CompiledModel, RunSpec) {
    let (name, rigid) = match dofs.strip_suffix("-rigid") {
        Some(n) => (n, true),
        None => (dofs, false),
    };
    let mut description = vehicle("ln-hopper", 6, name).expect("model");
    if rigid {
        for e in &mut description.elements {
            if let Element::CoulombFriction {
                stick_stiffness, ..
            } = e
            {
                *stick_stiffness = None;
            }
        }
    }
    let model = description.compile().expect("model");
    let mut s = RunSpec::new(20.0, duration, 1e-4);
    s.method = method;
    s.decimation = 10;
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
    (model, s)
}

fn compare(dofs: &str, duration: f64) {
    let cancel = CancelToken::new();
    let (model, mut reference) = bench_case(dofs, duration, RunMethod::DormandPrince);
    reference.rtol = 1e-11;
    reference.atol = 1e-14;
    let r = simulate(&model, &reference, &cancel, None).expect("reference");
    let n = r.dofs;
    let q = |state: &[f64]| -> Vec<f64> {
        state
            .chunks_exact(2 * n)
            .flat_map(|row| row[..n].to_vec())
            .collect()
    };
    let q_ref = q(&r.state);
    let scale = q_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "reference dopri5 rtol 1e-11: {} steps, {} rows, largest |q| {scale:.4e}",
        r.stats.steps,
        r.rows()
    );
    for method in [
        RunMethod::Rk4Events,
        RunMethod::Rk4,
        RunMethod::SemiImplicitEuler,
        RunMethod::DormandPrince,
    ] {
        let (_, s) = bench_case(dofs, duration, method);
        let x = simulate(&model, &s, &cancel, None).expect("runs");
        let err = q(&x.state)
            .iter()
            .zip(&q_ref)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "{:20} {} steps: largest displacement error {err:.3e} = {:.3e} of the largest |q|",
            method.name(),
            x.stats.steps,
            err / scale
        );
    }
}

fn batch(dofs: &str, duration: f64, threads: usize, repeats: usize, jobs: usize) {
    let (model, _) = bench_case(dofs, duration, RunMethod::Rk4Events);
    let specs: Vec<RunSpec> = (0..jobs)
        .map(|i| {
            let (_, mut s) = bench_case(dofs, duration, RunMethod::Rk4Events);
            s.speed = freightdyn_core::analysis::run::SpeedProfile::Constant(14.0 + 3.0 * i as f64);
            s
        })
        .collect();
    let batch_jobs: Vec<BatchJob<'_>> = specs
        .iter()
        .map(|s| BatchJob {
            model: &model,
            spec: s.clone(),
        })
        .collect();
    let cancel = CancelToken::new();
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let t0 = std::time::Instant::now();
        let out = simulate_batch(&batch_jobs, threads, &cancel, None).expect("runs");
        let wall = t0.elapsed().as_secs_f64();
        assert!(out.iter().all(|r| r.is_ok()));
        best = best.min(wall);
        println!("{jobs} jobs on {threads} threads: {:.2} ms", wall * 1e3);
    }
    println!("best {:.2} ms", best * 1e3);
}
