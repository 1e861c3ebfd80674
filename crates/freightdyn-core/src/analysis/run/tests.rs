use super::*;
use crate::analysis::linear::Linearization;
use crate::integrate::rk4_stable_step;
use crate::model::vehicles::{build_car, car_params, vehicle};

/// The L&N hopper (configuration 6) as `dofs`, with conical wheels (the table removed, its
/// numbers kept) and every friction element (rigid and Jenkins sliders) replaced by a viscous
/// damper and a spring in parallel with the friction's sinusoidal describing function at
/// 3.175 mm and 2 Hz: a linear model.
fn viscous_hopper(dofs: &str) -> CompiledModel {
    let mut p = car_params("ln-hopper", 6).unwrap();
    p.wheelset.geometry = None;
    let mut compiled = build_car(&p, dofs).unwrap().compile().unwrap();
    let omega = 2.0 * PI * 2.0;
    let mut springs = Vec::new();
    for (name, e) in compiled.element_names.iter().zip(&mut compiled.elements) {
        if let Resolved::Scalar { law, coordinate } = e {
            if law.friction().is_some() {
                let (k, c) = law.sinusoidal_df(3.175e-3, omega).unwrap();
                *law = ScalarLaw::Damper(c);
                springs.push((format!("{name}.equivalent_spring"), coordinate.clone(), k));
            }
        }
    }
    for (name, coordinate, k) in springs {
        compiled.element_names.push(name);
        compiled.elements.push(Resolved::Scalar {
            coordinate,
            law: ScalarLaw::Spring(k),
        });
    }
    compiled
}

/// Upward zero crossings (interpolated) and peaks (parabolic interpolation) of a record.
fn crossings_and_peaks(t: &[f64], x: &[f64]) -> (Vec<f64>, Vec<(f64, f64)>) {
    let mut up = Vec::new();
    let mut peaks = Vec::new();
    for i in 1..x.len() - 1 {
        if x[i - 1] < 0.0 && x[i] >= 0.0 {
            let f = x[i - 1] / (x[i - 1] - x[i]);
            up.push(t[i - 1] + f * (t[i] - t[i - 1]));
        }
        if x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0 {
            let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            let h = t[i] - t[i - 1];
            peaks.push((t[i] + d * h, b - 0.25 * (a - c) * d));
        }
    }
    (up, peaks)
}

/// Linear check: started in the real part of the least-damped mode, the simulated record's
/// frequency (from its zero crossings) and decay rate (from its peaks) agree with the eigenvalue.
fn linear_check(dofs: &str, speed: f64) -> (f64, f64) {
    linear_check_with(dofs, speed, RunMethod::Rk4, 1e-4)
}

fn linear_check_with(dofs: &str, speed: f64, method: RunMethod, step: f64) -> (f64, f64) {
    let compiled = viscous_hopper(dofs);
    let lin = Linearization::default();
    let lambda = compiled.rightmost_eigenvalue(speed, &lin).unwrap();
    let modes = compiled.modes(&[speed], &lin, None).unwrap();
    let m = modes.m;
    let j = (0..m)
        .filter(|&j| modes.eigenvalues[j].im > 0.0)
        .min_by(|&a, &b| {
            (modes.eigenvalues[a] - lambda)
                .norm()
                .total_cmp(&(modes.eigenvalues[b] - lambda).norm())
        })
        .unwrap();
    let lambda = modes.eigenvalues[j];
    assert!(
        lambda.im > 0.0,
        "an oscillatory least-damped mode: {lambda}"
    );
    let v: Vec<_> = (0..m).map(|r| modes.eigenvectors[r * m + j]).collect();
    // The DOF with the largest displacement entry, scaled to 0.1 mm.
    let n = m / 2;
    let k = (0..n)
        .max_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm()))
        .unwrap();
    let scale = 1e-4 / v[k].norm();
    let rot = v[k].conj() / v[k].norm();
    let initial: Vec<f64> = v.iter().map(|z| (z * rot).re * scale).collect();
    let period = 2.0 * PI / lambda.im;
    let duration = 6.0 * period;
    let mut spec = RunSpec::new(speed, duration, step);
    spec.method = method;
    spec.rtol = 1e-9;
    spec.atol = 1e-13;
    spec.decimation = (1e-4 / step).round().max(1.0) as usize;
    spec.initial_state = initial;
    let r = simulate(&compiled, &spec, &CancelToken::new(), None).unwrap();
    assert!(r.stopped_by.is_none());
    let x: Vec<f64> = (0..r.rows()).map(|i| r.state[i * 2 * n + k]).collect();
    let (up, peaks) = crossings_and_peaks(&r.time, &x);
    let freq = (up.len() - 1) as f64 / (up[up.len() - 1] - up[0]) * 2.0 * PI;
    let (p0, p1) = (peaks[0], peaks[peaks.len() - 1]);
    let sigma = (p1.1 / p0.1).ln() / (p1.0 - p0.0);
    let ef = (freq - lambda.im) / lambda.im;
    let es = (sigma - lambda.re) / lambda.re;
    (ef, es)
}

#[test]
fn linear_check_9dof_matches_the_eigen_analysis() {
    let (ef, es) = linear_check("9dof", 20.0);
    assert!(
        ef.abs() < 0.01 && es.abs() < 0.01,
        "frequency {ef:e}, decay {es:e}"
    );
}

#[test]
fn linear_check_9dof_dormand_prince_and_semi_implicit_euler() {
    // The adaptive method, recorded every 1e-4 s (its steps are its own), and the one-stage
    // semi-implicit Euler at the bench step 1e-4 s: the same 1 % as RK4.
    for (method, step) in [
        (RunMethod::DormandPrince, 1e-5),
        (RunMethod::SemiImplicitEuler, 1e-4),
    ] {
        let (ef, es) = linear_check_with("9dof", 20.0, method, step);
        assert!(
            ef.abs() < 0.01 && es.abs() < 0.01,
            "{}: frequency {ef:e}, decay {es:e}",
            method.name()
        );
    }
}

#[test]
fn linear_check_17dof_matches_the_eigen_analysis() {
    let (ef, es) = linear_check("17dof", 20.0);
    assert!(
        ef.abs() < 0.01 && es.abs() < 0.01,
        "frequency {ef:e}, decay {es:e}"
    );
}

#[test]
fn speed_profiles_integrate_exactly() {
    // The travelled distance against a fine trapezoidal sum of the speed.
    let profiles = [
        SpeedProfile::Constant(12.0),
        SpeedProfile::Ramp {
            from: 30.0,
            to: 20.0,
            start: 1.0,
            end: 4.0,
        },
        SpeedProfile::Steps {
            times: vec![0.0, 1.5, 2.5],
            speeds: vec![10.0, 14.0, 9.0],
        },
    ];
    for p in &profiles {
        p.validate().unwrap();
        let n = 600_000;
        let t_end = 6.0;
        let mut sum = 0.0;
        for i in 0..n {
            let (a, b) = (
                i as f64 * t_end / n as f64,
                (i + 1) as f64 * t_end / n as f64,
            );
            sum += 0.5 * (p.speed(a) + p.speed(b)) * (b - a);
        }
        assert!((p.distance(t_end) - sum).abs() < 1e-4, "{p:?}");
    }
    assert!(SpeedProfile::Constant(-1.0).validate().is_err());
    assert!(SpeedProfile::Steps {
        times: vec![0.0, 0.0],
        speeds: vec![1.0, 2.0]
    }
    .validate()
    .is_err());
}

#[test]
fn track_samples_interpolate_linearly_and_refuse_gaps() {
    let t = TrackSamples::new(0.5, vec![0.0, 1.0, 3.0], vec![], vec![]).unwrap();
    let (v, slope) = t.at(0.75);
    assert!(
        (v[0] - 2.0).abs() < 1e-15 && (slope - 4.0).abs() < 1e-15,
        "{v:?} {slope}"
    );
    assert!(TrackSamples::new(0.5, vec![0.0, f64::NAN], vec![], vec![]).is_err());
    assert!(TrackSamples::new(0.5, vec![0.0, 1.0], vec![0.0], vec![]).is_err());
}

#[test]
fn a_track_input_reaches_each_wheelset_with_its_delay() {
    // Rigid truck (two wheelsets at ±b): a pure alignment sine moves the wheelsets; with the
    // input delayed by 2b/V at the trailing wheelset, its response equals the leading one's
    // shifted by the delay (the truck is symmetric only in that sense for the inputs, so check
    // the inputs themselves through the system).
    let compiled = vehicle("rigid-truck", 1, "").unwrap().compile().unwrap();
    let mut sys = ModelSystem::new(&compiled, 10.0, Vec::new()).unwrap();
    let step = 0.01;
    let alignment: Vec<f64> = (0..5000).map(|i| (i as f64 * step).sin() * 1e-3).collect();
    sys.set_track(
        Some(TrackSamples::new(step, alignment, vec![], vec![]).unwrap()),
        5.0,
    );
    let offsets = sys.wheelset_offsets();
    assert_eq!(offsets.len(), 2);
    let spread = offsets.iter().copied().fold(0.0f64, f64::max);
    assert!(spread > 1.0, "wheelbase {spread}");
    // At time t the leading wheelset is at 5 + V t, the trailing one at 5 + V t − spread.
    let n = compiled.n();
    let y = vec![0.0; 2 * n];
    let mut forces = vec![0.0; compiled.elements.len()];
    let mut wheels = vec![WheelsetForces::default(); 2];
    let t = 0.37;
    sys.outputs(t, &y, &mut forces, &mut wheels);
    // The lateral creepage of each wheelset at rest: η = (ẏ − V ψ)/V with the contact's own
    // track position; the gravitational/creep response is the element's, so compare the force
    // of the trailing wheelset at t with that of the leading one at t − spread/V.
    let lead = offsets.iter().position(|&o| o == 0.0).unwrap();
    let trail = 1 - lead;
    let f_trail = forces_of(&compiled, &sys, t, trail);
    let f_lead = forces_of(&compiled, &sys, t - spread / 10.0, lead);
    assert!(
        (f_trail - f_lead).abs() <= 1e-9 * f_lead.abs().max(1.0),
        "{f_trail} vs {f_lead}"
    );
    assert!(f_lead.abs() > 0.0);
}

fn forces_of(compiled: &CompiledModel, sys: &ModelSystem<'_>, t: f64, w: usize) -> f64 {
    let n = compiled.n();
    let y = vec![0.0; 2 * n];
    let mut forces = vec![0.0; compiled.elements.len()];
    let mut wheels = vec![WheelsetForces::default(); 2];
    sys.outputs(t, &y, &mut forces, &mut wheels);
    wheels[w].generalised[1]
}

fn hopper() -> CompiledModel {
    vehicle("ln-hopper", 6, "9dof").unwrap().compile().unwrap()
}

#[test]
fn batches_equal_serial_runs_bit_for_bit() {
    let compiled = hopper();
    let step = 0.05;
    let alignment: Vec<f64> = (0..20_000)
        .map(|i| 2e-3 * ((i as f64 * step * 0.3).sin() + 0.5 * (i as f64 * step * 1.7).cos()))
        .collect();
    let track = TrackSamples::new(step, alignment, vec![], vec![]).unwrap();
    let specs: Vec<RunSpec> = [12.0, 15.0, 18.0, 21.0]
        .iter()
        .map(|&v| {
            // 0.5 ms: at 12 m/s the flange root of the hopper's table limits RK4 below 1 ms.
            let mut s = RunSpec::new(v, 1.0, 5e-4);
            s.track = Some(track.clone());
            s.dither = Some(Dither {
                amplitude: 0.2,
                frequency: 10.0,
            });
            s.decimation = 5;
            s
        })
        .collect();
    let cancel = CancelToken::new();
    let serial: Vec<RunResult> = specs
        .iter()
        .map(|s| simulate(&compiled, s, &cancel, None).unwrap())
        .collect();
    let jobs: Vec<BatchJob<'_>> = specs
        .iter()
        .map(|s| BatchJob {
            model: &compiled,
            spec: s.clone(),
        })
        .collect();
    let progress = AtomicUsize::new(0);
    let batched = simulate_batch(&jobs, 2, &cancel, Some(&progress)).unwrap();
    for (a, b) in serial.iter().zip(&batched) {
        let b = b.as_ref().unwrap();
        assert_eq!(a, b);
        assert!(a.state.iter().any(|&v| v != 0.0));
    }
    assert_eq!(progress.load(Ordering::Relaxed), 4 * 2000);
}

#[test]
fn a_cancelled_batch_keeps_what_finished() {
    let compiled = hopper();
    let cancel = CancelToken::new();
    cancel.cancel();
    let jobs = vec![
        BatchJob {
            model: &compiled,
            spec: RunSpec::new(15.0, 0.5, 1e-3),
        };
        3
    ];
    let out = simulate_batch(&jobs, 2, &cancel, None).unwrap();
    assert!(out
        .iter()
        .all(|r| matches!(r, Err(CoreError::Cancelled { .. }))));
    // A run cancelled while running keeps its samples.
    let token = CancelToken::new();
    let t2 = token.clone();
    let progress = AtomicUsize::new(0);
    let spec = RunSpec::new(15.0, 200.0, 1e-3);
    let r = std::thread::scope(|s| {
        let h = s.spawn(|| simulate(&compiled, &spec, &token, Some(&progress)).unwrap());
        while progress.load(Ordering::Relaxed) < 5000 {
            std::thread::yield_now();
        }
        t2.cancel();
        h.join().unwrap()
    });
    assert!(r.cancelled && r.rows() > 5000 && r.rows() < 200_000);
    assert!(r.state.iter().all(|v| v.is_finite()));
}

#[test]
fn bad_input_is_refused_before_running() {
    let compiled = hopper();
    let mut spec = RunSpec::new(15.0, 1.0, 0.05);
    let e = check(&compiled, &spec).unwrap_err();
    assert!(e.to_string().contains("stability limit"), "{e}");
    spec.step = 1e-3;
    spec.speed = SpeedProfile::Constant(-3.0);
    assert!(check(&compiled, &spec).is_err());
    spec.speed = SpeedProfile::Constant(15.0);
    spec.track = Some(TrackSamples::new(0.1, vec![0.0; 50], vec![], vec![]).unwrap());
    let e = check(&compiled, &spec).unwrap_err();
    assert!(e.to_string().contains("record covers"), "{e}");
    spec.track = None;
    spec.initial_state = vec![0.0; 3];
    assert!(check(&compiled, &spec).is_err());
}

#[test]
fn a_run_beyond_the_geometry_table_stops_cleanly() {
    // The hopper's tables span ±15 mm: a large lateral forcer on the front truck pushes the
    // wheelsets beyond them; the run stops with a divergence event and keeps only finite results.
    // (The presets carry their axle load, so such a push lifts a wheel first: the derailment
    // checks keep running but do not stop the run here.)
    let compiled = hopper();
    let lateral = compiled
        .dof_names
        .iter()
        .position(|d| d == "front_truck.lateral")
        .unwrap();
    let mut spec = RunSpec::new(15.0, 3.0, 1e-3);
    spec.forcers.push(Forcer {
        coordinate: vec![(lateral, 1.0)],
        force: 6e6,
        start: 0.0,
        rise: 0.2,
        release: 3.0,
    });
    spec.events.stop_on_derailment = false;
    let r = simulate(&compiled, &spec, &CancelToken::new(), None).unwrap();
    let stop = r.stopped_by.as_ref().expect("stopped");
    assert_eq!(stop.kind, EventKind::Divergence, "{}", stop.message);
    assert!(
        stop.message.contains("table") || stop.message.contains("beyond"),
        "{}",
        stop.message
    );
    assert!(r.rows() > 10 && r.time[r.rows() - 1] < 3.0);
    assert!(r
        .state
        .iter()
        .chain(&r.element_forces)
        .chain(&r.wheels)
        .all(|v| v.is_finite()));
}

/// The simulator's right-hand side at rest, differentiated by finite differences, is the linear
/// state matrix of the eigen analysis (the linear 9-DOF car of [`viscous_hopper`]).
#[test]
fn the_right_hand_side_linearises_to_the_state_matrix() {
    use crate::integrate::SwitchedSystem;
    let compiled = viscous_hopper("9dof");
    let lin = Linearization::default();
    let a = compiled
        .linearise(&lin)
        .unwrap()
        .state_matrix(20.0)
        .unwrap();
    let sys = ModelSystem::new(&compiled, 20.0, Vec::new()).unwrap();
    let m = 2 * compiled.n();
    let mut d0 = vec![0.0; m];
    let mut d1 = vec![0.0; m];
    let y0 = vec![0.0; m];
    sys.rhs(0.0, &y0, &mut d0);
    for j in 0..m {
        let mut y = y0.clone();
        let h = 1e-7;
        y[j] = h;
        sys.rhs(0.0, &y, &mut d1);
        for i in 0..m {
            let num = (d1[i] - d0[i]) / h;
            let lin = a[i * m + j];
            assert!(
                (num - lin).abs() <= 1e-5 * (num.abs() + lin.abs()) + 1e-6,
                "A[{i}][{j}]: finite difference {num:e}, state matrix {lin:e}"
            );
        }
    }
}

/// Events are checked at every step, not only at the recorded samples: the divergence event of a
/// forced run is the same whatever the decimation, and its time is located inside the step where
/// the limit was crossed (between the two step ends, by linear interpolation of |y|).
#[test]
fn events_are_checked_at_every_step_and_located_within_it() {
    let compiled = hopper();
    let lateral = compiled
        .dof_names
        .iter()
        .position(|d| d == "front_truck.lateral")
        .unwrap();
    let run = |decimation: usize| {
        let mut spec = RunSpec::new(15.0, 1.0, 1e-3);
        spec.decimation = decimation;
        spec.events.divergence_limit = Some(4e-3);
        spec.forcers.push(Forcer {
            coordinate: vec![(lateral, 1.0)],
            force: 2e6,
            start: 0.0,
            rise: 0.2,
            release: 1.0,
        });
        simulate(&compiled, &spec, &CancelToken::new(), None).unwrap()
    };
    let (a, b) = (run(1), run(37));
    let (ea, eb) = (a.stopped_by.clone().unwrap(), b.stopped_by.clone().unwrap());
    assert_eq!(ea.kind, EventKind::Divergence, "{}", ea.message);
    assert_eq!(ea, eb);
    // With every step recorded, the located time lies between the last two samples (the step
    // that crossed), strictly after the previous step's end.
    let rows = a.rows();
    let (t0, t1) = (a.time[rows - 2], a.time[rows - 1]);
    assert!(
        ea.time > t0 && ea.time <= t1,
        "{} not in ({t0}, {t1}]",
        ea.time
    );
    // The interpolated crossing: |y| equals the limit there to second order in the step.
    let y0 = a.wheelset_lateral[(rows - 2) * a.wheelsets + eb.wheelset.unwrap()].abs();
    let y1 = a.wheelset_lateral[(rows - 1) * a.wheelsets + eb.wheelset.unwrap()].abs();
    let expected = t0 + (4e-3 - y0) / (y1 - y0) * (t1 - t0);
    assert!(
        (ea.time - expected).abs() < 1e-12,
        "{} vs {expected}",
        ea.time
    );
}

#[test]
fn dormand_prince_runs_match_rk4_on_the_nonlinear_car() {
    // The hopper with its friction and tables, 0.5 s from a 3 mm disturbance: the adaptive run
    // at tight tolerances against RK4 at 1e-4 s on the same 1 ms grid (two methods of different
    // order and step: agreement to 1e-6 of the motion's size checks both).
    let compiled = hopper();
    let dof = compiled
        .dof_names
        .iter()
        .position(|d| d == "front_truck.lateral")
        .unwrap();
    let spec = |method: RunMethod| {
        let mut s = RunSpec::new(20.0, 0.5, 1e-4);
        s.method = method;
        s.decimation = 10;
        s.rtol = 1e-9;
        s.atol = 1e-12;
        s.disturbances.push(Disturbance {
            dof,
            displacement: 3e-3,
            velocity: 0.0,
        });
        s
    };
    let cancel = CancelToken::new();
    let rk = simulate(&compiled, &spec(RunMethod::Rk4Events), &cancel, None).unwrap();
    let dp = simulate(&compiled, &spec(RunMethod::DormandPrince), &cancel, None).unwrap();
    assert_eq!(dp.method, RunMethod::DormandPrince);
    assert_eq!(rk.time, dp.time);
    let n = compiled.n();
    let q_scale = (0..rk.rows())
        .flat_map(|r| rk.state[r * 2 * n..r * 2 * n + n].iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let err = rk
        .state
        .chunks_exact(2 * n)
        .zip(dp.state.chunks_exact(2 * n))
        .flat_map(|(a, b)| a[..n].iter().zip(&b[..n]).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max);
    assert!(
        err < 1e-6 * q_scale,
        "displacements differ by {err:e} (scale {q_scale:e})"
    );
    // Reproducible and bit-identical in a batch.
    let jobs = vec![
        BatchJob {
            model: &compiled,
            spec: spec(RunMethod::DormandPrince),
        };
        2
    ];
    for r in simulate_batch(&jobs, 2, &cancel, None).unwrap() {
        assert_eq!(r.unwrap(), dp);
    }
}

#[test]
fn crossings_are_interpolated_linearly() {
    assert!((crossing(Some((1.0, 2.0)), 2.0, -2.0) - 1.5).abs() < 1e-15);
    assert!((crossing(None, 2.0, -2.0) - 2.0).abs() < 1e-15);
    // Already beyond at the previous sample: the present time.
    assert!((crossing(Some((1.0, -1.0)), 2.0, -2.0) - 2.0).abs() < 1e-15);
}

/// A restrained wheelset (lateral spring k_y, mass m) whose wheel/rail element has no creep (so
/// it is a pure lateral force of its table) and a table that is a soft spring k_t over the tread
/// and, over the one flange-root segment [g, g + Δy] on each side, a stiff spring k_f (the
/// lateral force's jump while the contact angle jumps to the flange): in flange contact the
/// wheelset is a mass on the spring k_y + k_f, λ = ±i·ω, and RK4's limit is exactly
/// h = 2√2/ω (the imaginary-axis end of its stability region, R(iy) of modulus 1 at y = 2√2).
fn flange_wheelset(k_tread: f64, k_flange: f64) -> CompiledModel {
    use crate::model::{ConstraintFunctions, CreepCoefficients, Element, Model};
    let (dy, g) = (0.25e-3, 10.0e-3);
    let y: Vec<f64> = (-60..=60).map(|i| i as f64 * dy).collect();
    // Q_y(y) odd: −k_t·y over the tread, −k_f over the flange-root segment, −k_t beyond.
    let force = |x: f64| {
        let a = x.abs();
        let q = if a <= g {
            k_tread * a
        } else if a <= g + dy {
            k_tread * g + k_flange * (a - g)
        } else {
            k_tread * (a - dy) + k_flange * dy
        };
        -q * x.signum()
    };
    let angle = |x: f64| {
        // δ_R − δ_L: a tread slope, then each wheel at 1.2 rad on its flange.
        if x.abs() <= g {
            5.0 * x
        } else {
            2.4 * x.signum()
        }
    };
    let geometry = ConstraintFunctions {
        delta_r: vec![0.0; y.len()],
        contact_angle_difference: y.iter().map(|&x| angle(x)).collect(),
        roll: vec![0.0; y.len()],
        lateral_force: y.iter().map(|&x| force(x)).collect(),
        right: None,
        left: None,
        y,
    };
    let mut m = Model::from_toml(crate::model::tests::WHEELSET).unwrap();
    m.elements.pop();
    m.elements.push(Element::WheelRail {
        name: "contact".into(),
        lateral: [("ws.lateral".to_string(), 1.0)].into_iter().collect(),
        yaw: [("ws.yaw".to_string(), 1.0)].into_iter().collect(),
        torsion: None,
        creep: CreepCoefficients {
            f11: 0.0,
            f22: 0.0,
            f23: 0.0,
            f33: 0.0,
        },
        creep_scale: 1.0,
        conicity: 0.0,
        rolling_radius: 0.457,
        contact_half_spacing: 0.75,
        gravitational_stiffness: 0.0,
        gravitational_yaw_stiffness: 0.0,
        contact_angle_slope: 0.0,
        roll_slope: 0.0,
        geometry: Some(Box::new(geometry)),
        contact: None,
        position: 0.0,
    });
    m.compile().unwrap()
}

#[test]
fn the_step_limit_sees_the_flange_root_of_the_table() {
    let (m, ky) = (1250.0, 1.0e6); // the restrained wheelset's mass [kg] and spring [N/m]
    let (kt, kf) = (2.0e6, 4.0e9);
    let model = flange_wheelset(kt, kf);
    let closed = |k: f64| 2.0 * 2f64.sqrt() / (k / m).sqrt();
    for method in [Method::Rk4, Method::Rk4Events] {
        let limit = step_limit(&model, 20.0, method).unwrap().unwrap();
        let want = closed(ky + kf);
        assert!(
            (limit.step - want).abs() < 1e-6 * want,
            "{} vs {want}",
            limit.step
        );
        // The root segment of either flange (the table is odd: both give the same gains).
        assert!(
            limit.state.contains("flange contact of contact")
                && (limit.state.contains("y = 10.00 to 10.25 mm")
                    || limit.state.contains("y = -10.25 to -10.00 mm")),
            "{}",
            limit.state
        );
        assert_eq!(stable_step(&model, 20.0, method).unwrap(), Some(limit.step));
    }
    // The centred linearisation alone (the tread's describing function at 3.175 mm: k_t) gives
    // the much larger step the check used to allow.
    let a = model.state_matrix(20.0, &Linearization::default()).unwrap();
    let centred = eigen_step_limit(
        &mut ModalWork::new(4),
        &a,
        4,
        Method::Rk4,
        f64::INFINITY,
        20.0,
    )
    .unwrap()
    .unwrap();
    assert!((centred - closed(ky + kt)).abs() < 1e-6 * centred);
    // Semi-implicit Euler: h²ω² = 4, h = 2/ω.
    let sie = step_limit(&model, 20.0, Method::SemiImplicitEuler)
        .unwrap()
        .unwrap();
    let want = 2.0 / ((ky + kf) / m).sqrt();
    assert!(
        (sie.step - want).abs() < 1e-6 * want,
        "{} vs {want}",
        sie.step
    );
    // The check refuses a step just above the limit, naming the state, and takes one below.
    let h = closed(ky + kf);
    let spec = RunSpec::new(20.0, 0.01, 1.01 * h);
    let e = check(&model, &spec).unwrap_err().to_string();
    assert!(
        e.contains("stability limit") && e.contains("flange contact of contact"),
        "{e}"
    );
    let ok = check(&model, &RunSpec::new(20.0, 0.01, 0.99 * h)).unwrap();
    assert_eq!(ok.stable_step, Some(limit_of(&model)));
}

fn limit_of(model: &CompiledModel) -> f64 {
    stable_step(model, 20.0, Method::Rk4Events)
        .unwrap()
        .unwrap()
}

#[test]
fn the_hopper_step_limit_is_set_by_the_flange_root() {
    // The 9 DOF L&N hopper with its tabulated AAR-1B geometry at 25 mph: the flange-root segment
    // of its table (12.25–12.50 mm) sets the limit, well below the centred 2.6 ms; 1 ms is
    // refused (docs/validation/simulation.md: the runs at 0.8 ms and above are unstable there).
    let model = hopper();
    let v = 25.0 * 0.44704;
    let limit = step_limit(&model, v, Method::Rk4Events).unwrap().unwrap();
    assert!(limit.step > 0.7e-3 && limit.step < 0.76e-3, "{limit:?}");
    assert!(
        limit
            .state
            .contains("flange contact of front_truck.leading_contact"),
        "{limit:?}"
    );
    let e = check(&model, &RunSpec::new(v, 1.0, 1e-3))
        .unwrap_err()
        .to_string();
    assert!(e.contains("flange contact"), "{e}");
    assert!(check(&model, &RunSpec::new(v, 1.0, 5e-4)).is_ok());
}

#[test]
fn contact_states_equal_the_linearisation_with_overrides() {
    // The step check's state matrices (the centred one with the wheel/rail gains' differences
    // added) against the linearisation with the same numbers as overrides, for every contact
    // state of the hopper's table, joints stuck.
    let model = hopper();
    let plan = step_plan(&model);
    assert!(plan.contact.len() > 50, "{}", plan.contact.len());
    let lin = plan.free.clone();
    let n = model.n();
    let minv = nalgebra::DMatrix::from_row_slice(n, n, &model.mass)
        .try_inverse()
        .unwrap();
    let minv: Vec<f64> = (0..n * n).map(|k| minv[(k / n, k % n)]).collect();
    let centred: Vec<Option<WheelRailParams>> = model
        .element_names
        .iter()
        .zip(&model.elements)
        .map(|(name, e)| match e {
            Resolved::WheelRail { element, .. } => {
                Some(wheel_rail_linear_params(name, element, &lin).unwrap())
            }
            Resolved::Scalar { .. } => None,
        })
        .collect();
    let v = 11.176;
    let a0 = model.state_matrix(v, &lin).unwrap();
    for (what, gains) in plan.contact.iter() {
        let mut with = lin.clone();
        for g in gains {
            let name = &model.element_names[g.element];
            with.overrides
                .insert(format!("{name}.conicity"), g.conicity.unwrap());
            with.overrides.insert(
                format!("{name}.gravitational_stiffness"),
                g.gravitational_stiffness,
            );
            with.overrides.insert(
                format!("{name}.contact_angle_slope"),
                g.contact_angle_slope.unwrap(),
            );
            with.overrides
                .insert(format!("{name}.roll_slope"), g.roll_slope.unwrap());
        }
        let want = model.state_matrix(v, &with).unwrap();
        let got = contact_state_matrix(&model, &a0, &minv, &centred, gains, v);
        let scale = want.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        for (x, z) in got.iter().zip(&want) {
            assert!((x - z).abs() < 1e-11 * scale, "{what}: {x} vs {z}");
        }
    }
}

#[test]
fn the_shortened_rk4_scan_equals_the_full_one() {
    // Over the left half plane (angles 90°..270° in 0.1° steps, two moduli), the scan started at
    // h·|λ| = 2.6 gives rk4_stable_step bit for bit.
    for k in 0..=1800 {
        let th = std::f64::consts::FRAC_PI_2 + k as f64 * PI / 1800.0;
        for r in [1.0, 3732.14] {
            let (re, im) = (r * th.cos(), r * th.sin());
            let re = re.min(0.0);
            assert_eq!(
                rk4_stable_step_from(re, im, 2600).to_bits(),
                rk4_stable_step(re, im).to_bits(),
                "{th} {r}"
            );
        }
    }
}
