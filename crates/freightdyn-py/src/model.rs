//! Bindings of `freightdyn_core::model`: the compiled-model handle (a model description validated
//! and compiled once, from JSON or TOML, reused by every analysis call) and its analyses.

use crate::errors::{run_cancellable, run_detached};
use freightdyn_core::analysis::linear::Linearization;
use freightdyn_core::analysis::modal::{track, Modes, C64};
use freightdyn_core::model::compile::CompiledModel;
use freightdyn_core::model::Model;
use freightdyn_core::CoreError;
use numpy::{
    Complex64, PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
};
use pyo3::prelude::*;

fn parse_lin(lin_json: &str) -> Result<Linearization, CoreError> {
    // The text comes from `Linearization.to_json`; a syntax error means a non-finite number
    // (Python writes NaN), which is reported as such rather than as a JSON position.
    serde_json::from_str(lin_json).map_err(|e| {
        CoreError::InvalidModel(if e.is_syntax() {
            "linearisation: an amplitude or frequency is not a finite number".to_string()
        } else {
            format!("cannot read linearisation: {e}")
        })
    })
}

/// A model description validated and compiled once (DOFs numbered, coordinates resolved, mass
/// matrix built), reused by every analysis call.
#[pyclass(name = "CompiledModel", module = "freightdyn._core", frozen)]
pub struct PyCompiledModel {
    model: Model,
    compiled: CompiledModel,
}

/// Plausibility warnings of a model (JSON text); `InvalidModelError` for impossible values (see
/// `freightdyn_core::model::plausible`).
#[pyfunction]
fn model_plausibility(py: Python<'_>, model_json: &str) -> PyResult<Vec<String>> {
    let text = model_json.to_owned();
    run_detached(py, move || {
        freightdyn_core::model::plausible::check_plausible(&Model::from_json(&text)?)
    })
}

impl PyCompiledModel {
    /// The compiled model (for the other binding modules).
    pub(crate) fn compiled(&self) -> &CompiledModel {
        &self.compiled
    }

    fn build(model: Model) -> Result<PyCompiledModel, CoreError> {
        let compiled = model.compile()?;
        Ok(PyCompiledModel { model, compiled })
    }
}

#[pymethods]
impl PyCompiledModel {
    /// Compile a model from its JSON description.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<PyCompiledModel> {
        let text = text.to_owned();
        run_detached(py, move || PyCompiledModel::build(Model::from_json(&text)?))
    }

    /// Compile a model from TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<PyCompiledModel> {
        let text = text.to_owned();
        run_detached(py, move || PyCompiledModel::build(Model::from_toml(&text)?))
    }

    /// The description as JSON text.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        run_detached(py, || self.model.to_json())
    }

    /// The description as TOML text.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        run_detached(py, || self.model.to_toml())
    }

    /// DOF names in matrix order.
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.compiled.dof_names.clone()
    }

    /// Element names in description order.
    #[getter]
    fn element_names(&self) -> Vec<String> {
        self.compiled.element_names.clone()
    }

    /// A new compiled model with one parameter changed, named by a dotted path
    /// (`"<element>.<field>"`, nested fields with more dots, or `"<body>.<dof>.inertia"`), the
    /// value in the field's SI unit.
    fn with_parameter(&self, py: Python<'_>, path: &str, value: f64) -> PyResult<PyCompiledModel> {
        let path = path.to_owned();
        run_detached(py, move || {
            PyCompiledModel::build(self.model.with_parameter(&path, value)?)
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "CompiledModel({:?}, {} DOFs, {} elements)",
            self.model.name,
            self.compiled.n(),
            self.compiled.elements.len()
        )
    }
}

/// Linearised M, C(V), K(V) at one speed \[m/s\], each an n×n array.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn model_matrices<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    speed: f64,
    linearization_json: &str,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let lin = linearization_json.to_owned();
    let lm = run_detached(py, move || {
        model.compiled.linear_matrices(speed, &parse_lin(&lin)?)
    })?;
    let n = lm.n;
    let shape = |v: Vec<f64>| {
        PyArray1::from_vec(py, v)
            .reshape([n, n])
            .map(|a| a.into_any())
    };
    Ok((shape(lm.mass)?, shape(lm.damping)?, shape(lm.stiffness)?))
}

/// State matrices A(V) for every speed \[m/s\], an array of shape (len(speeds), 2n, 2n).
#[pyfunction]
fn model_state_matrices<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    speeds: PyReadonlyArray1<'py, f64>,
    linearization_json: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let speeds: Vec<f64> = speeds.as_slice()?.to_vec();
    let lin = linearization_json.to_owned();
    let count = speeds.len();
    let (s, data) = run_detached(py, move || {
        let linear = model.compiled.linearise(&parse_lin(&lin)?)?;
        let s = 2 * linear.n();
        let mut data = Vec::with_capacity(count * s * s);
        for v in &speeds {
            data.extend(linear.state_matrix(*v)?);
        }
        Ok::<_, CoreError>((s, data))
    })?;
    Ok(PyArray1::from_vec(py, data)
        .reshape([count, s, s])?
        .into_any())
}

fn c64s(v: &[C64]) -> Vec<Complex64> {
    v.iter().map(|z| Complex64::new(z.re, z.im)).collect()
}

/// Speeds per chunk between checks for Ctrl-C.
const CHUNK: usize = 64;

/// Eigenvalues (s, m), eigenvectors (s, m, m; columns are modes) and residuals (s, m) at every
/// speed \[m/s\], tracked across speeds if `track`. Interruptible between chunks of speeds.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn model_modes<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    speeds: PyReadonlyArray1<'py, f64>,
    linearization_json: &str,
    track: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let speeds: Vec<f64> = speeds.as_slice()?.to_vec();
    let compiled = &model.compiled;
    let lin_text = linearization_json.to_owned();
    let lin = run_detached(py, move || parse_lin(&lin_text))?;
    let m = 2 * compiled.n();
    let mut modes = Modes::empty(m);
    for chunk in speeds.chunks(CHUNK) {
        let part = run_detached(py, || compiled.modes(chunk, &lin, None))?;
        modes.append(part);
        py.check_signals()?;
    }
    if track {
        modes = run_cancellable(py, move || Ok::<_, CoreError>(modes.tracked()))?;
    }
    let s = modes.speeds;
    let vals = PyArray1::from_vec(py, c64s(&modes.eigenvalues))
        .reshape([s, m])?
        .into_any();
    let vecs = PyArray1::from_vec(py, c64s(&modes.eigenvectors))
        .reshape([s, m, m])?
        .into_any();
    let res = PyArray1::from_vec(py, modes.residuals)
        .reshape([s, m])?
        .into_any();
    Ok((vals, vecs, res))
}

/// Mode-tracking permutations (s, m) for eigenvalues (s, m) and eigenvectors (s, k, m).
#[pyfunction]
fn track_modes<'py>(
    py: Python<'py>,
    eigenvalues: PyReadonlyArray2<'py, Complex64>,
    eigenvectors: PyReadonlyArray3<'py, Complex64>,
) -> PyResult<Bound<'py, PyAny>> {
    let shape = eigenvalues.as_array().shape().to_vec();
    let vshape = eigenvectors.as_array().shape().to_vec();
    let (s, m) = (shape[0], shape[1]);
    if vshape != [s, m, m] {
        return Err(crate::errors::to_pyerr(
            py,
            freightdyn_core::ErrorKind::InvalidInput,
            format!("eigenvectors must have shape ({s}, {m}, {m}), got {vshape:?}"),
        ));
    }
    let vals: Vec<C64> = eigenvalues
        .as_array()
        .iter()
        .map(|z| C64::new(z.re, z.im))
        .collect();
    let vecs: Vec<C64> = eigenvectors
        .as_array()
        .iter()
        .map(|z| C64::new(z.re, z.im))
        .collect();
    let perm = run_detached(py, move || Ok::<_, CoreError>(track(&vals, &vecs, s, m)))?;
    Ok(
        PyArray1::from_vec(py, perm.into_iter().map(|p| p as i64).collect())
            .reshape([s, m])?
            .into_any(),
    )
}

/// Linear critical speed: None, or (speed \[m/s\], bracket \[m/s\], (Re λ, Im λ) \[1/s\], shape (n,)).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn model_critical_speed<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    linearization_json: &str,
    v_min: f64,
    v_max: f64,
    step: f64,
    tolerance: f64,
) -> PyResult<Option<(f64, f64, (f64, f64), Bound<'py, PyAny>)>> {
    let lin = linearization_json.to_owned();
    let found = run_cancellable(py, move || {
        model
            .compiled
            .critical_speed(&parse_lin(&lin)?, v_min, v_max, step, tolerance)
    })?;
    Ok(match found {
        None => None,
        Some(c) => Some((
            c.speed,
            c.bracket,
            (c.eigenvalue.re, c.eigenvalue.im),
            PyArray1::from_vec(py, c64s(&c.shape)).into_any(),
        )),
    })
}

/// Add this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCompiledModel>()?;
    m.add(
        "LINEARIZATION_DEFAULT_AMPLITUDE",
        freightdyn_core::analysis::linear::DEFAULT_AMPLITUDE,
    )?;
    m.add(
        "LINEARIZATION_DEFAULT_FREQUENCY",
        freightdyn_core::analysis::linear::DEFAULT_FREQUENCY,
    )?;
    m.add_function(wrap_pyfunction!(model_plausibility, m)?)?;
    m.add_function(wrap_pyfunction!(model_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(model_state_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(model_modes, m)?)?;
    m.add_function(wrap_pyfunction!(model_critical_speed, m)?)?;
    m.add_function(wrap_pyfunction!(track_modes, m)?)?;
    Ok(())
}
