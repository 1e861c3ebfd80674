//! Bindings of `freightdyn_core::analysis::response`: transfer functions, response PSDs, the
//! covariance (Lyapunov) computation and the vertical check models. Argument conversion only.

use crate::errors::{run_cancellable, run_detached};
use crate::model::{parse_lin, PyCompiledModel};
use freightdyn_core::analysis::modal::C64;
use freightdyn_core::analysis::response::{
    lyapunov_row_major, output_psd, ForcedSystem, Output, ProfileContact, ShapingFilter,
    TrackInput, Transfer,
};
use freightdyn_core::CoreError;
use numpy::{
    Complex64, PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
};
use pyo3::prelude::*;

fn json<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> Result<T, CoreError> {
    serde_json::from_str(text).map_err(|e| CoreError::InvalidArgument(format!("{what}: {e}")))
}

fn inputs(names: &[String]) -> Result<Vec<TrackInput>, CoreError> {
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

struct Spec {
    lin: freightdyn_core::analysis::linear::Linearization,
    inputs: Vec<TrackInput>,
    profile: Vec<ProfileContact>,
    outputs: Vec<Output>,
}

fn spec(
    lin: &str,
    input_names: &[String],
    profile_json: &str,
    outputs_json: &str,
) -> Result<Spec, CoreError> {
    Ok(Spec {
        lin: parse_lin(lin)?,
        inputs: inputs(input_names)?,
        profile: json("profile contacts", profile_json)?,
        outputs: json("outputs", outputs_json)?,
    })
}

/// Transfer functions: (H of shape (frequencies, outputs, inputs), output names, units, input
/// names, delays \[s\] per input and point of application). Interruptible.
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn response_transfer<'py>(
    py: Python<'py>,
    model: &PyCompiledModel,
    linearization_json: &str,
    speed: f64,
    input_names: Vec<String>,
    profile_json: &str,
    outputs_json: &str,
    omega: PyReadonlyArray1<'py, f64>,
) -> PyResult<(
    Bound<'py, PyAny>,
    Vec<String>,
    Vec<String>,
    Vec<String>,
    Vec<Vec<f64>>,
)> {
    let omega = omega.as_slice()?.to_vec();
    let (lin, prof, outs) = (
        linearization_json.to_owned(),
        profile_json.to_owned(),
        outputs_json.to_owned(),
    );
    let compiled = model.compiled();
    let (t, delays): (Transfer, Vec<Vec<f64>>) = run_cancellable(py, move || {
        let s = spec(&lin, &input_names, &prof, &outs)?;
        let sys = ForcedSystem::new(compiled, &s.lin, speed, &s.inputs, &s.profile, &s.outputs)?;
        Ok::<_, CoreError>((sys.transfer(&omega)?, sys.delays()))
    })?;
    let (nf, no, ni) = (t.omega.len(), t.outputs.len(), t.inputs.len());
    let values: Vec<Complex64> = t
        .values
        .iter()
        .map(|z| Complex64::new(z.re, z.im))
        .collect();
    let arr = PyArray1::from_vec(py, values)
        .reshape([nf, no, ni])?
        .into_any();
    Ok((
        arr,
        t.outputs,
        t.units.iter().map(|u| u.to_string()).collect(),
        t.inputs.iter().map(|u| u.to_string()).collect(),
        delays,
    ))
}

/// Output PSDs (frequencies, outputs) from H (frequencies, outputs, inputs) and the one-sided
/// input cross-spectral matrix (frequencies, inputs, inputs): S_y = H S Hᴴ.
#[pyfunction]
fn response_output_psd<'py>(
    py: Python<'py>,
    transfer: PyReadonlyArray3<'py, Complex64>,
    input_psd: PyReadonlyArray3<'py, Complex64>,
) -> PyResult<Bound<'py, PyAny>> {
    let shape = transfer.as_array().shape().to_vec();
    let sshape = input_psd.as_array().shape().to_vec();
    let (nf, no, ni) = (shape[0], shape[1], shape[2]);
    if sshape != [nf, ni, ni] {
        return Err(crate::errors::to_pyerr(
            py,
            freightdyn_core::ErrorKind::InvalidInput,
            format!("input_psd must have shape ({nf}, {ni}, {ni}), got {sshape:?}"),
        ));
    }
    let t = Transfer {
        omega: vec![0.0; nf],
        outputs: vec![String::new(); no],
        units: vec![""; no],
        inputs: vec![""; ni],
        values: transfer
            .as_array()
            .iter()
            .map(|z| C64::new(z.re, z.im))
            .collect(),
    };
    let s: Vec<C64> = input_psd
        .as_array()
        .iter()
        .map(|z| C64::new(z.re, z.im))
        .collect();
    let out = run_detached(py, move || output_psd(&t, &s))?;
    Ok(PyArray1::from_vec(py, out).reshape([nf, no])?.into_any())
}

/// Output variances from the covariance of the model driven by one input through a shaping
/// filter (a (m, m), b (m), c (m), in distance); +inf for outputs fed by white noise.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn response_covariance(
    py: Python<'_>,
    model: &PyCompiledModel,
    linearization_json: &str,
    speed: f64,
    input_name: String,
    profile_json: &str,
    outputs_json: &str,
    filter_json: &str,
) -> PyResult<Vec<f64>> {
    let (lin, prof, outs, filt) = (
        linearization_json.to_owned(),
        profile_json.to_owned(),
        outputs_json.to_owned(),
        filter_json.to_owned(),
    );
    let compiled = model.compiled();
    run_cancellable(py, move || {
        let s = spec(&lin, &[input_name], &prof, &outs)?;
        let f: ShapingFilter = json("shaping filter", &filt)?;
        let sys = ForcedSystem::new(compiled, &s.lin, speed, &s.inputs, &s.profile, &s.outputs)?;
        sys.covariance_variances(&f)
    })
}

/// One-sided spatial PSD \[m²/(rad/m)\] of a shaping filter at spatial frequencies \[rad/m\].
#[pyfunction]
fn shaping_filter_psd<'py>(
    py: Python<'py>,
    filter_json: &str,
    big_omega: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let w = big_omega.as_slice()?.to_vec();
    let filt = filter_json.to_owned();
    let out = run_detached(py, move || {
        let f: ShapingFilter = json("shaping filter", &filt)?;
        f.psd(&w)
    })?;
    Ok(PyArray1::from_vec(py, out).into_any())
}

/// The solution P of A P + P Aᵀ + Q = 0 (A stable), Bartels–Stewart.
#[pyfunction]
fn solve_lyapunov<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let (sa, sq) = (a.as_array().shape().to_vec(), q.as_array().shape().to_vec());
    let n = sa[0];
    if sa != [n, n] || sq != [n, n] {
        return Err(crate::errors::to_pyerr(
            py,
            freightdyn_core::ErrorKind::InvalidInput,
            format!("A and Q must be square and of one size, got {sa:?} and {sq:?}"),
        ));
    }
    let av: Vec<f64> = a.as_array().iter().copied().collect();
    let qv: Vec<f64> = q.as_array().iter().copied().collect();
    let out = run_detached(py, move || lyapunov_row_major(&av, &qv, n))?;
    Ok(PyArray1::from_vec(py, out).reshape([n, n])?.into_any())
}

/// A built-in vertical model: (model JSON, profile contacts as (element, position \[m\])).
#[pyfunction]
fn vertical_vehicle(
    py: Python<'_>,
    name: &str,
    config: u32,
) -> PyResult<(String, Vec<(String, f64)>)> {
    let name = name.to_owned();
    run_detached(py, move || {
        let car = freightdyn_core::model::vehicles::vertical_vehicle(&name, config)?;
        Ok::<_, CoreError>((
            car.model.to_json()?,
            car.profile_contacts
                .into_iter()
                .map(|c| (c.element, c.position))
                .collect(),
        ))
    })
}

/// Add this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(response_transfer, m)?)?;
    m.add_function(wrap_pyfunction!(response_output_psd, m)?)?;
    m.add_function(wrap_pyfunction!(response_covariance, m)?)?;
    m.add_function(wrap_pyfunction!(shaping_filter_psd, m)?)?;
    m.add_function(wrap_pyfunction!(solve_lyapunov, m)?)?;
    m.add_function(wrap_pyfunction!(vertical_vehicle, m)?)?;
    m.add(
        "VERTICAL_VEHICLES",
        freightdyn_core::model::vehicles::VERTICAL_VEHICLES.to_vec(),
    )?;
    Ok(())
}
