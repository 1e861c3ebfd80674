//! Bindings of the integrators on a compiled model (`freightdyn_core::integrate`,
//! `freightdyn_core::analysis::simulate::ModelSystem`): states at requested times, for reference
//! runs and the peer benchmark.

use crate::errors::run_interruptible;
use freightdyn_core::analysis::simulate::ModelSystem;
use freightdyn_core::integrate::{
    AdaptiveSettings, Discard, DormandPrince, FixedStep, Integrator, Method,
};
use freightdyn_core::model::Model;
use freightdyn_core::{CancelToken, CoreError};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Counts and timing of a run.
#[derive(Default)]
struct Counts {
    steps: usize,
    rejected: usize,
    events: usize,
    rhs_evaluations: usize,
    seconds: f64,
}

fn bad(name: &'static str, value: f64, reason: &'static str) -> CoreError {
    CoreError::InvalidInput {
        name,
        value,
        reason,
    }
}

/// Integrate the model through `times` (the first is the start); the states at each time.
#[allow(clippy::too_many_arguments)]
fn run_model(
    model_json: &str,
    speed: f64,
    initial: &[f64],
    times: &[f64],
    method: &str,
    rtol: f64,
    atol: f64,
    step: f64,
    cancel: &CancelToken,
) -> Result<(Vec<f64>, Counts), CoreError> {
    let compiled = Model::from_json(model_json)?.compile()?;
    let mut system = ModelSystem::new(&compiled, speed, Vec::new())?;
    let dim = 2 * compiled.dof_names.len();
    if initial.len() != dim {
        return Err(CoreError::InvalidArgument(format!(
            "initial_state has {} entries; the model has {dim} states [q, q̇]",
            initial.len()
        )));
    }
    if times.len() < 2 {
        return Err(CoreError::InvalidArgument(format!(
            "times has {} entries; give the start time and at least one output time [s]",
            times.len()
        )));
    }
    for w in times.windows(2) {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(bad(
                "times",
                w[1],
                "must be finite and strictly increasing [s]",
            ));
        }
    }
    let mut y = initial.to_vec();
    let mut out = Vec::with_capacity(times.len() * dim);
    out.extend_from_slice(&y);
    let mut counts = Counts::default();
    let started = std::time::Instant::now();
    let failure = |system: &ModelSystem<'_>, e: CoreError| system.take_error().unwrap_or(e);
    if method == "dopri5" {
        let settings = AdaptiveSettings::new(rtol, atol)?;
        let mut it = DormandPrince::new(settings, &system)?;
        for w in times.windows(2) {
            let s = it
                .run(&mut system, w[0], &mut y, w[1], cancel, &mut Discard)
                .map_err(|e| failure(&system, e))?;
            counts.steps += s.run.steps;
            counts.events += s.run.events;
            counts.rejected += s.rejected;
            counts.rhs_evaluations += s.rhs_evaluations;
            out.extend_from_slice(&y);
        }
    } else {
        let m = Method::from_name(method).ok_or_else(|| {
            CoreError::InvalidArgument(format!(
                "unknown method {method:?}; expected dopri5, rk4, rk4-events or semi-implicit-euler"
            ))
        })?;
        let mut it = Integrator::new(FixedStep::new(m, step)?, &system)?;
        for w in times.windows(2) {
            let n = ((w[1] - w[0]) / step).round();
            if n < 1.0 || (n * step - (w[1] - w[0])).abs() > 1e-9 * (w[1] - w[0]) {
                return Err(bad(
                    "times",
                    w[1] - w[0],
                    "each interval [s] must be a whole number of fixed steps",
                ));
            }
            let s = it
                .run(&mut system, w[0], &mut y, n as usize, cancel, &mut Discard)
                .map_err(|e| failure(&system, e))?;
            counts.steps += s.steps;
            counts.events += s.events;
            counts.rhs_evaluations += s.steps * 4;
            out.extend_from_slice(&y);
        }
    }
    counts.seconds = started.elapsed().as_secs_f64();
    Ok((out, counts))
}

/// Integrate a compiled model (its JSON) at constant speed from `initial_state` \[q, q̇\] through
/// `times` \[s\] (the first is the start) with `method` (dopri5 with `rtol`/`atol`, or a fixed
/// method with `step` \[s\]); returns the states at `times` and the run's counts and wall time.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (model_json, *, speed, initial_state, times, method, rtol = 1e-6, atol = 1e-9, step = 0.0))]
fn integrate_model<'py>(
    py: Python<'py>,
    model_json: &str,
    speed: f64,
    initial_state: PyReadonlyArray1<'py, f64>,
    times: PyReadonlyArray1<'py, f64>,
    method: &str,
    rtol: f64,
    atol: f64,
    step: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let initial = initial_state.as_slice()?.to_vec();
    let dim = initial.len();
    let times = times.as_slice()?.to_vec();
    let text = model_json.to_owned();
    let method_name = method.to_owned();
    let cancel = CancelToken::new();
    let token = cancel.clone();
    let (outcome, interrupt) = run_interruptible(py, &cancel, move || {
        run_model(
            &text,
            speed,
            &initial,
            &times,
            &method_name,
            rtol,
            atol,
            step,
            &token,
        )
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    let (states, counts) = outcome?;
    let rows = states.len() / dim.max(1);
    let out = PyDict::new(py);
    let array = PyArray1::from_vec(py, states).reshape([rows, dim])?;
    out.set_item("states", array)?;
    out.set_item("steps", counts.steps)?;
    out.set_item("rejected", counts.rejected)?;
    out.set_item("events", counts.events)?;
    out.set_item("rhs_evaluations", counts.rhs_evaluations)?;
    out.set_item("seconds", counts.seconds)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(integrate_model, m)?)?;
    Ok(())
}
