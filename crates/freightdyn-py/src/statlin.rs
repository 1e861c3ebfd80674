//! Bindings of `freightdyn_core::analysis::statlin`: the statistical-linearisation random
//! response as a dict of numpy arrays. A run that stops before consistency comes back with what
//! it found and `error = (exception name, message)`; the Python layer raises it with the partial
//! result attached. Argument conversion only.

use crate::errors::{exception_name, run_cancellable};
use crate::model::{parse_lin, PyCompiledModel};
use freightdyn_core::analysis::modal::C64;
use freightdyn_core::analysis::response::{ProfileContact, ShapingFilter, TrackInput};
use freightdyn_core::analysis::statlin::{
    statistical_linearization, GeometryTail, InputSpectra, JenkinsClosure, StatLinOptions,
    StatLinResult,
};
use freightdyn_core::CoreError;
use numpy::{Complex64, PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn json<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> Result<T, CoreError> {
    serde_json::from_str(text).map_err(|e| CoreError::InvalidArgument(format!("{what}: {e}")))
}

fn track_inputs(names: &[String]) -> Result<Vec<TrackInput>, CoreError> {
    names
        .iter()
        .map(|n| {
            json::<TrackInput>("track input", &format!("{n:?}")).map_err(|_| {
                CoreError::InvalidArgument(format!(
                    "unknown track input {n:?}; expected alignment, cross_level, gauge or profile"
                ))
            })
        })
        .collect()
}

fn result_dict<'py>(py: Python<'py>, r: StatLinResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (nf, no, ne) = (r.omega.len(), r.outputs.len(), r.elements.len());
    d.set_item("speed", r.speed)?;
    d.set_item("elements", r.elements)?;
    d.set_item("element_rms", PyArray1::from_vec(py, r.element_rms))?;
    d.set_item(
        "element_rate_rms",
        PyArray1::from_vec(py, r.element_rate_rms),
    )?;
    d.set_item(
        "element_response_rms",
        PyArray1::from_vec(py, r.element_response_rms),
    )?;
    d.set_item(
        "element_response_rate_rms",
        PyArray1::from_vec(py, r.element_response_rate_rms),
    )?;
    let gains: Vec<Vec<(String, f64)>> = r
        .gains
        .iter()
        .map(|g| g.iter().map(|(k, v)| (k.to_string(), *v)).collect())
        .collect();
    d.set_item("gains", gains)?;
    d.set_item("outputs", r.outputs)?;
    d.set_item(
        "units",
        r.units.iter().map(|u| u.to_string()).collect::<Vec<_>>(),
    )?;
    d.set_item("rms", PyArray1::from_vec(py, r.rms))?;
    d.set_item("omega", PyArray1::from_vec(py, r.omega))?;
    d.set_item("psd", PyArray1::from_vec(py, r.psd).reshape([nf, no])?)?;
    let nfe = r.element_psd.len().checked_div(ne).unwrap_or(nf);
    d.set_item(
        "element_psd",
        PyArray1::from_vec(py, r.element_psd).reshape([nfe, ne])?,
    )?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("history", PyArray1::from_vec(py, r.history))?;
    d.set_item("converged", r.converged)?;
    d.set_item(
        "linearization_json",
        serde_json::to_string(&r.linearization).map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("linearisation to JSON: {e}"))
        })?,
    )?;
    d.set_item(
        "error",
        r.error
            .as_ref()
            .map(|e| (exception_name(e.kind()), e.to_string())),
    )?;
    Ok(d)
}

/// Statistical linearisation (see `freightdyn_core::analysis::statlin`) of `model` at `speed`
/// \[m/s\] for the track inputs `input_names`: either the one-sided input cross-spectral matrix
/// `input_psd` (frequencies, inputs, inputs) \[m²/(rad/s)\] at `omega` \[rad/s\], or a shaping
/// filter `filter_json` (one input). A dict with `elements`, `element_rms`, `element_rate_rms`,
/// `gains` (per element a list of (quantity, value)), `outputs`, `units`, `rms`, `omega`, `psd`
/// (frequencies, outputs), `element_psd` (frequencies, elements), `iterations`, `history`,
/// `converged`, `linearization_json`, `error`, `element_response_rms`,
/// `element_response_rate_rms`. `geometry_tail` is `"refuse"` (table-only describing functions)
/// or `"hold"` (tables continued by their end values); `hold` names elements kept at their
/// starting RMS. `jenkins_closure` is `"rayleigh"` (a (stiffness, damping) pair per Jenkins
/// element) or `"bouc-wen"` (Wen's hysteretic closure of exponent `bouc_wen_exponent`).
/// Interruptible.
#[pyfunction]
#[pyo3(signature = (model, speed, input_names, omega, input_psd, filter_json, linearization_json, profile_json, tolerance, max_iterations, relaxation, geometry_tail = "refuse", hold = None, jenkins_closure = "rayleigh", bouc_wen_exponent = 5.0))]
#[allow(clippy::too_many_arguments)]
fn model_statistical_linearization<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    speed: f64,
    input_names: Vec<String>,
    omega: Option<PyReadonlyArray1<'py, f64>>,
    input_psd: Option<PyReadonlyArray3<'py, Complex64>>,
    filter_json: Option<String>,
    linearization_json: &str,
    profile_json: &str,
    tolerance: f64,
    max_iterations: usize,
    relaxation: f64,
    geometry_tail: &str,
    hold: Option<Vec<String>>,
    jenkins_closure: &str,
    bouc_wen_exponent: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (tail_name, hold) = (geometry_tail.to_owned(), hold.unwrap_or_default());
    let closure_name = jenkins_closure.to_owned();
    let grid = match (omega, input_psd) {
        (Some(w), Some(s)) => Some((
            w.as_slice()?.to_vec(),
            s.as_array()
                .iter()
                .map(|z| C64::new(z.re, z.im))
                .collect::<Vec<C64>>(),
        )),
        _ => None,
    };
    let (lin, prof) = (linearization_json.to_owned(), profile_json.to_owned());
    let compiled = model.compiled();
    let r = run_cancellable(py, move || {
        let inputs = track_inputs(&input_names)?;
        let tail = match tail_name.as_str() {
            "refuse" => GeometryTail::Refuse,
            "hold" => GeometryTail::Hold,
            other => {
                return Err(CoreError::InvalidArgument(format!(
                    "geometry_tail {other:?}: expected \"refuse\" or \"hold\""
                )))
            }
        };
        let jenkins_closure = match closure_name.as_str() {
            "rayleigh" => JenkinsClosure::Rayleigh,
            "bouc-wen" => JenkinsClosure::BoucWen {
                exponent: bouc_wen_exponent,
            },
            other => {
                return Err(CoreError::InvalidArgument(format!(
                    "jenkins_closure {other:?}: expected \"rayleigh\" or \"bouc-wen\""
                )))
            }
        };
        let spectra = match (grid, filter_json) {
            (Some((omega, psd)), None) => InputSpectra::Grid { omega, psd },
            (None, Some(f)) => InputSpectra::Filter(json::<ShapingFilter>("shaping filter", &f)?),
            _ => {
                return Err(CoreError::InvalidArgument(
                    "give either the input PSD on a frequency grid or a shaping filter".into(),
                ))
            }
        };
        let options = StatLinOptions {
            tolerance,
            max_iterations,
            relaxation,
            base: parse_lin(&lin)?,
            profile: json::<Vec<ProfileContact>>("profile contacts", &prof)?,
            geometry_tail: tail,
            hold,
            jenkins_closure,
        };
        statistical_linearization(compiled, speed, &inputs, &spectra, &options, None)
    })?;
    result_dict(py, r)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(model_statistical_linearization, m)?)?;
    Ok(())
}
