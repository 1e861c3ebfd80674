//! Bindings of the track irregularity spectra and synthesis (`freightdyn_core::track`).

use crate::errors::{run_detached, to_pyerr, Kinded};
use freightdyn_core::track::spectrum::{Channel, ChannelSpectrum};
use freightdyn_core::track::synth::{synthesize, Method, Synthesis};
use freightdyn_core::track::TrackError;
use freightdyn_core::{CancelToken, ErrorKind};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

impl Kinded for TrackError {
    fn error_kind(&self) -> ErrorKind {
        self.kind()
    }
}

fn invalid(py: Python<'_>, msg: String) -> PyErr {
    to_pyerr(py, ErrorKind::InvalidInput, msg)
}

fn parse_channel(py: Python<'_>, name: &str) -> PyResult<Channel> {
    Channel::from_name(name).ok_or_else(|| {
        invalid(
            py,
            format!(
                "unknown channel {name:?}; expected one of alignment, profile, cross_level, gauge"
            ),
        )
    })
}

/// The spectrum of one irregularity channel (one-sided in Ω \[rad/m\], S in \[m²/(rad/m)\]).
#[pyclass(name = "TrackSpectrum", module = "freightdyn._core", frozen)]
struct PyTrackSpectrum {
    inner: ChannelSpectrum,
}

#[pymethods]
impl PyTrackSpectrum {
    /// FRA class 1–6 spectrum of a channel.
    #[staticmethod]
    fn fra(py: Python<'_>, track_class: i64, channel: &str) -> PyResult<Self> {
        let channel = parse_channel(py, channel)?;
        let class = u8::try_from(track_class).unwrap_or(0);
        let inner = ChannelSpectrum::fra(class, channel).map_err(|_| {
            invalid(
                py,
                format!("FRA track class = {track_class}: expected an integer from 1 to 6"),
            )
        })?;
        Ok(Self { inner })
    }

    /// ERRI / ORE B176 low or high disturbance spectrum of a channel.
    #[staticmethod]
    fn erri(py: Python<'_>, level: &str, channel: &str) -> PyResult<Self> {
        let channel = parse_channel(py, channel)?;
        let high = match level {
            "low" => false,
            "high" => true,
            _ => {
                return Err(invalid(
                    py,
                    format!("ERRI level {level:?}: expected 'low' or 'high'"),
                ))
            }
        };
        Ok(Self {
            inner: ChannelSpectrum::Erri { high, channel },
        })
    }

    /// A table (Ω \[rad/m\], S \[m²/(rad/m)\]) interpolated log-log.
    #[staticmethod]
    fn table(py: Python<'_>, omega: Vec<f64>, psd: Vec<f64>) -> PyResult<Self> {
        let inner = run_detached(py, || ChannelSpectrum::table(&omega, &psd))?;
        Ok(Self { inner })
    }

    /// S = P(Ω²)/Q(Ω²) (coefficients ascending) valid on `validity` \[rad/m\].
    #[staticmethod]
    fn rational(
        py: Python<'_>,
        numerator: Vec<f64>,
        denominator: Vec<f64>,
        validity: (f64, f64),
    ) -> PyResult<Self> {
        let inner = run_detached(py, || {
            ChannelSpectrum::rational(&numerator, &denominator, validity)
        })?;
        Ok(Self { inner })
    }

    /// S(Ω) \[m²/(rad/m)\] at each Ω \[rad/m\].
    fn psd<'py>(
        &self,
        py: Python<'py>,
        omega: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = omega.as_slice()?.to_vec();
        let inner = &self.inner;
        let out = run_detached(py, || {
            w.iter()
                .map(|&x| inner.psd(x))
                .collect::<Result<Vec<f64>, TrackError>>()
        })?;
        Ok(out.into_pyarray(py))
    }

    /// ∫ S dΩ over \[omega_min, omega_max\] \[m²\].
    fn integral(&self, py: Python<'_>, omega_min: f64, omega_max: f64) -> PyResult<f64> {
        let inner = &self.inner;
        run_detached(py, || inner.integral(omega_min, omega_max))
    }

    /// The band (Ω_min, Ω_max) \[rad/m\] where the spectrum is valid.
    #[getter]
    fn validity(&self) -> (f64, f64) {
        self.inner.validity()
    }

    /// A short description.
    #[getter]
    fn description(&self) -> String {
        self.inner.describe()
    }

    fn __repr__(&self) -> String {
        format!("TrackSpectrum({})", self.inner.describe())
    }
}

/// Synthesise one realisation per spectrum (GIL released). Returns a dict with `channels`
/// (n_channels × n array \[m\]), `omega` \[rad/m\], `variance` \[m²\] and `period` \[m\].
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (spectra, *, length, step, omega_min, omega_max, method, seed, components=None, correlation=None))]
fn track_synthesize<'py>(
    py: Python<'py>,
    spectra: Vec<PyRef<'py, PyTrackSpectrum>>,
    length: f64,
    step: f64,
    omega_min: f64,
    omega_max: f64,
    method: &str,
    seed: u64,
    components: Option<usize>,
    correlation: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let method = Method::from_name(method).ok_or_else(|| {
        invalid(
            py,
            format!("unknown synthesis method {method:?}; expected 'cosines' or 'ifft'"),
        )
    })?;
    let specs: Vec<ChannelSpectrum> = spectra.iter().map(|s| s.inner.clone()).collect();
    let settings = Synthesis {
        length,
        step,
        omega_min,
        omega_max,
        method,
        seed,
        components,
        correlation,
    };
    let cancel = CancelToken::new();
    let r = run_detached(py, || synthesize(&specs, &settings, &cancel))?;
    let nc = r.channels.len();
    let n = r.channels.first().map_or(0, Vec::len);
    let flat: Vec<f64> = r.channels.into_iter().flatten().collect();
    let out = PyDict::new(py);
    out.set_item("channels", flat.into_pyarray(py).reshape([nc, n])?)?;
    out.set_item("omega", r.omega.into_pyarray(py))?;
    out.set_item("variance", r.variance)?;
    out.set_item("period", r.period)?;
    Ok(out)
}

/// Register the track bindings.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrackSpectrum>()?;
    m.add_function(wrap_pyfunction!(track_synthesize, m)?)?;
    Ok(())
}
