//! Bindings of `freightdyn_core::analysis::{quasilinear, periodic}`: the quasi-linear limit-cycle
//! branch and the continuation of exact periodic orbits, as dicts of numpy arrays. A branch that
//! stops early comes back with what it found and `error = (exception name, message)`; the Python
//! layer raises it with the partial branch attached.

use crate::errors::{exception_name, run_cancellable};
use crate::model::{parse_lin, PyCompiledModel};
use freightdyn_core::analysis::periodic::{
    model_branch, model_branch_from_state, ModelFlow, PeriodicBranch, PeriodicOptions,
};
use freightdyn_core::analysis::quasilinear::{
    limit_cycle_branch, reference_row, BranchPoint, QuasiLinearBranch, QuasiLinearOptions,
};
use freightdyn_core::CoreError;
use numpy::{Complex64, PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn branch_point(p: Option<BranchPoint>) -> Option<(f64, f64, bool)> {
    p.map(|b| (b.speed, b.amplitude, b.fold))
}

fn error_pair(e: &Option<CoreError>) -> Option<(&'static str, String)> {
    e.as_ref()
        .map(|e| (exception_name(e.kind()), e.to_string()))
}

#[allow(clippy::too_many_arguments)]
fn ql_options(
    reference: Option<String>,
    amplitude_min: f64,
    amplitude_max: f64,
    amplitude_step: f64,
    speed_min: f64,
    speed_max: f64,
    speed_guess: Option<f64>,
    linearization_json: &str,
) -> Result<QuasiLinearOptions, CoreError> {
    Ok(QuasiLinearOptions {
        reference,
        amplitude_min,
        amplitude_max,
        amplitude_step,
        speed_min,
        speed_max,
        speed_guess,
        base: parse_lin(linearization_json)?,
        ..QuasiLinearOptions::default()
    })
}

fn ql_dict<'py>(py: Python<'py>, b: QuasiLinearBranch) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&freightdyn_core::analysis::quasilinear::QuasiLinearPoint) -> f64| {
        b.points.iter().map(f).collect::<Vec<f64>>()
    };
    d.set_item("reference", &b.reference)?;
    d.set_item("elements", b.elements.clone())?;
    d.set_item("amplitude", PyArray1::from_vec(py, col(&|p| p.amplitude)))?;
    d.set_item("speed", PyArray1::from_vec(py, col(&|p| p.speed)))?;
    d.set_item("frequency", PyArray1::from_vec(py, col(&|p| p.frequency)))?;
    d.set_item(
        "growth_slope",
        PyArray1::from_vec(py, col(&|p| p.growth_slope)),
    )?;
    d.set_item(
        "stable",
        PyArray1::from_vec(py, b.points.iter().map(|p| p.stable).collect::<Vec<bool>>()),
    )?;
    let k = b.elements.len();
    let flat: Vec<f64> = b
        .points
        .iter()
        .flat_map(|p| p.element_amplitudes.iter().copied())
        .collect();
    d.set_item(
        "element_amplitudes",
        PyArray1::from_vec(py, flat).reshape([b.points.len(), k])?,
    )?;
    d.set_item("point_a", branch_point(b.point_a))?;
    d.set_item("point_b", branch_point(b.point_b))?;
    d.set_item("error", error_pair(&b.error))?;
    Ok(d)
}

/// The quasi-linear limit-cycle branch (see `freightdyn_core::analysis::quasilinear`): a dict
/// with `reference`, `elements`, arrays `amplitude` \[m\], `speed` \[m/s\], `frequency` \[rad/s\],
/// `growth_slope` \[1/(s·m)\], `stable`, `element_amplitudes` (points, elements) \[m\],
/// `point_a`/`point_b` (speed \[m/s\], amplitude \[m\], fold) or None, `error` or None.
#[pyfunction]
#[pyo3(signature = (model, reference, amplitude_min, amplitude_max, amplitude_step, speed_min, speed_max, speed_guess, linearization_json))]
#[allow(clippy::too_many_arguments)]
fn model_limit_cycles_quasilinear<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    reference: Option<String>,
    amplitude_min: f64,
    amplitude_max: f64,
    amplitude_step: f64,
    speed_min: f64,
    speed_max: f64,
    speed_guess: Option<f64>,
    linearization_json: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let lin = linearization_json.to_owned();
    let b = run_cancellable(py, move || {
        let o = ql_options(
            reference,
            amplitude_min,
            amplitude_max,
            amplitude_step,
            speed_min,
            speed_max,
            speed_guess,
            &lin,
        )?;
        limit_cycle_branch(&model.compiled, &o, None)
    })?;
    ql_dict(py, b)
}

fn periodic_dict<'py>(
    py: Python<'py>,
    (b, reference): (PeriodicBranch, String),
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("reference", reference)?;
    let col = |f: &dyn Fn(&freightdyn_core::analysis::periodic::PeriodicOrbit) -> f64| {
        b.points.iter().map(f).collect::<Vec<f64>>()
    };
    d.set_item("speed", PyArray1::from_vec(py, col(&|p| p.parameter)))?;
    d.set_item("amplitude", PyArray1::from_vec(py, col(&|p| p.amplitude)))?;
    d.set_item("frequency", PyArray1::from_vec(py, col(&|p| p.frequency())))?;
    d.set_item("period", PyArray1::from_vec(py, col(&|p| p.period)))?;
    d.set_item(
        "floquet_max",
        PyArray1::from_vec(py, col(&|p| p.floquet_max)),
    )?;
    d.set_item(
        "stable",
        PyArray1::from_vec(py, b.points.iter().map(|p| p.stable).collect::<Vec<bool>>()),
    )?;
    d.set_item(
        "newton_iterations",
        PyArray1::from_vec(
            py,
            b.points
                .iter()
                .map(|p| p.newton_iterations as u64)
                .collect::<Vec<u64>>(),
        ),
    )?;
    let dim = b.points.first().map_or(0, |p| p.multipliers.len());
    let mult: Vec<Complex64> = b
        .points
        .iter()
        .flat_map(|p| p.multipliers.iter().map(|z| Complex64::new(z.re, z.im)))
        .collect();
    d.set_item(
        "multipliers",
        PyArray1::from_vec(py, mult).reshape([b.points.len(), dim])?,
    )?;
    let states: Vec<f64> = b
        .points
        .iter()
        .flat_map(|p| p.initial_state.iter().copied())
        .collect();
    d.set_item(
        "initial_state",
        PyArray1::from_vec(py, states).reshape([b.points.len(), dim])?,
    )?;
    let bif = |v: &[freightdyn_core::analysis::periodic::Bifurcation]| {
        v.iter()
            .map(|x| (x.parameter, x.amplitude))
            .collect::<Vec<_>>()
    };
    d.set_item("folds", bif(&b.folds))?;
    d.set_item("period_doublings", bif(&b.period_doublings))?;
    d.set_item("error", error_pair(&b.error))?;
    Ok(d)
}

/// Continuation of the exact periodic orbits in speed (see
/// `freightdyn_core::analysis::periodic`), started from the quasi-linear cycle of the branch
/// point nearest `start_amplitude` \[m\] and continued towards lower (`direction` −1) or higher
/// (+1) speed within \[speed_min, speed_max\] \[m/s\]. A dict with arrays `speed` \[m/s\],
/// `amplitude` \[m\], `frequency` \[rad/s\], `period` \[s\], `floquet_max`, `stable`, `multipliers`
/// (points, dim), `initial_state` (points, dim), lists `folds` and `period_doublings` of (speed,
/// amplitude), `newton_iterations` per point, and `error`; dim = 2n plus one slider position per
/// Jenkins friction element.
#[pyfunction]
#[pyo3(signature = (model, reference, start_amplitude, amplitude_step, speed_min, speed_max, linearization_json, steps_per_period, max_points, step, direction))]
#[allow(clippy::too_many_arguments)]
fn model_limit_cycles_continuation<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    reference: Option<String>,
    start_amplitude: f64,
    amplitude_step: f64,
    speed_min: f64,
    speed_max: f64,
    linearization_json: &str,
    steps_per_period: usize,
    max_points: usize,
    step: f64,
    direction: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let lin = linearization_json.to_owned();
    let b = run_cancellable(py, move || {
        if !(start_amplitude.is_finite() && start_amplitude > 0.0) {
            return Err(CoreError::InvalidInput {
                name: "start_amplitude",
                value: start_amplitude,
                reason: "must be finite and > 0 [m]",
            });
        }
        // A model the shooting cannot take (a singular mass matrix) fails before any work.
        ModelFlow::new(&model.compiled)?;
        let o = ql_options(
            reference.clone(),
            (start_amplitude - 2.0 * amplitude_step).max(0.5 * start_amplitude),
            start_amplitude,
            amplitude_step,
            speed_min,
            speed_max,
            None,
            &lin,
        )?;
        let ql = limit_cycle_branch(&model.compiled, &o, None)?;
        let start = ql
            .points
            .last()
            .cloned()
            .ok_or_else(|| CoreError::Stopped("no quasi-linear cycle to start from".into()))?;
        if let Some(e) = ql.error {
            if start.amplitude < 0.999 * start_amplitude {
                return Err(e);
            }
        }
        let opts = PeriodicOptions {
            steps_per_period,
            max_points,
            step,
            step_max: 4.0 * step,
            param_min: speed_min,
            param_max: speed_max,
            direction,
            ..PeriodicOptions::default()
        };
        let name = reference_row(&model.compiled, reference.as_deref())?.0;
        let b = model_branch(&model.compiled, reference.as_deref(), &start, opts, None)?;
        Ok((b, name))
    })?;
    periodic_dict(py, b)
}

/// Continuation of the exact periodic orbits in speed from a guess of one orbit (e.g. a cycle
/// settled in a simulation): `initial_state` \[q, q̇\] (2n values \[m, rad, m/s, rad/s\]) or the
/// full shooting state \[q, q̇, z\], its `period` \[s\] and `speed` \[m/s\], flowed
/// `settle_periods` periods before the first correction; otherwise as
/// `model_limit_cycles_continuation` (the same dict).
#[pyfunction]
#[pyo3(signature = (model, reference, initial_state, period, speed, settle_periods, speed_min, speed_max, steps_per_period, max_points, step, direction))]
#[allow(clippy::too_many_arguments)]
fn model_limit_cycles_continuation_from<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    reference: Option<String>,
    initial_state: Vec<f64>,
    period: f64,
    speed: f64,
    settle_periods: usize,
    speed_min: f64,
    speed_max: f64,
    steps_per_period: usize,
    max_points: usize,
    step: f64,
    direction: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let b = run_cancellable(py, move || {
        for (name, v, unit) in [
            ("period", period, "must be finite and > 0 [s]"),
            ("speed", speed, "must be finite and > 0 [m/s]"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::InvalidInput {
                    name,
                    value: v,
                    reason: unit,
                });
            }
        }
        let opts = PeriodicOptions {
            steps_per_period,
            max_points,
            step,
            step_max: 4.0 * step,
            param_min: speed_min,
            param_max: speed_max,
            direction,
            ..PeriodicOptions::default()
        };
        let name = reference_row(&model.compiled, reference.as_deref())?.0;
        let b = model_branch_from_state(
            &model.compiled,
            reference.as_deref(),
            &initial_state,
            period,
            speed,
            settle_periods,
            opts,
            None,
        )?;
        Ok((b, name))
    })?;
    periodic_dict(py, b)
}

/// Add this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(model_limit_cycles_quasilinear, m)?)?;
    m.add_function(wrap_pyfunction!(model_limit_cycles_continuation, m)?)?;
    m.add_function(wrap_pyfunction!(model_limit_cycles_continuation_from, m)?)?;
    Ok(())
}
