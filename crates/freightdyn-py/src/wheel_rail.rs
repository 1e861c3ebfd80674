//! Bindings of the nonlinear wheel/rail element (`freightdyn_core::elements::wheel_rail`): its
//! forces at many states, and the describing functions of tabulated geometry.

use crate::errors::run_detached;
use freightdyn_core::analysis::linear::Excitation;
use freightdyn_core::elements::wheel_rail::{
    geometry_gains, TrackInputs, WheelRailLaw, WheelsetForces, WheelsetState,
};
use freightdyn_core::model::compile::Resolved;
use freightdyn_core::model::{ConstraintFunctions, Model};
use freightdyn_core::CoreError;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Per-contact quantities written per state: name and number of values per wheel.
const DETAILS: [(&str, usize); 11] = [
    ("lateral_position", 1),
    ("rolling_radius", 1),
    ("contact_angle", 1),
    ("normal_force", 1),
    ("creepage", 3),
    ("creep_force", 3),
    ("semi_axes", 2),
    ("flange", 1),
    ("lateral_force", 1),
    ("vertical_force", 1),
    ("l_over_v", 1),
];

fn element_law(model_json: &str, element: &str) -> Result<WheelRailLaw, CoreError> {
    let c = Model::from_json(model_json)?.compile()?;
    for (name, e) in c.element_names.iter().zip(c.elements) {
        if name == element {
            if let Resolved::WheelRail { element, .. } = e {
                return Ok(*element);
            }
            return Err(CoreError::InvalidModel(format!(
                "element {element:?} is not a wheel/rail element"
            )));
        }
    }
    Err(CoreError::InvalidModel(format!(
        "the model has no element {element:?}"
    )))
}

fn push(out: &WheelsetForces, data: &mut [Vec<f64>]) {
    data[0].extend_from_slice(&out.generalised);
    for d in [&out.right, &out.left] {
        let values: [&[f64]; 11] = [
            &[d.lateral_position],
            &[d.rolling_radius],
            &[d.contact_angle],
            &[d.normal_force],
            &[d.creepage.longitudinal, d.creepage.lateral, d.creepage.spin],
            &[d.forces.fx, d.forces.fy, d.forces.mz],
            &d.semi_axes,
            &[if d.flange { 1.0 } else { 0.0 }],
            &[d.lateral_force],
            &[d.vertical_force],
            &[d.l_over_v],
        ];
        for (k, v) in values.iter().enumerate() {
            data[k + 1].extend_from_slice(v);
        }
    }
}

/// Forces of the wheel/rail element `element` of a model (JSON) at `states` (n × 6: y \[m\],
/// ψ \[rad\], ϑ \[rad\], ẏ \[m/s\], ψ̇ \[rad/s\], ϑ̇ \[rad/s\]), forward speed `speed` \[m/s\] and track inputs
/// `track` (n × 4: alignment \[m\], alignment rate \[m/s\], cross-level \[m\], gauge widening \[m\]; None
/// for none). Returns a dict: `generalised` (n × 3: Q_y \[N\], Q_ψ \[N·m\], Q_ϑ \[N·m\]) and per contact
/// (axis 1: right, left) the quantities of `ContactDetail`.
#[pyfunction]
#[pyo3(signature = (model_json, element, states, speed, track=None))]
fn wheel_rail_forces<'py>(
    py: Python<'py>,
    model_json: &str,
    element: &str,
    states: PyReadonlyArray2<'py, f64>,
    speed: f64,
    track: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let shape = states.shape().to_vec();
    if shape[1] != 6 {
        return Err(crate::errors::to_pyerr(
            py,
            freightdyn_core::ErrorKind::InvalidInput,
            format!(
                "states must have 6 columns (y, yaw, torsion and their rates), got {}",
                shape[1]
            ),
        ));
    }
    let n = shape[0];
    let x: Vec<f64> = states.as_array().iter().copied().collect();
    let t: Option<Vec<f64>> = match &track {
        Some(t) => {
            if t.shape() != [n, 4] {
                return Err(crate::errors::to_pyerr(
                    py,
                    freightdyn_core::ErrorKind::InvalidInput,
                    format!(
                        "track must have shape ({n}, 4) (alignment, alignment rate, cross-level, \
                         gauge), got {:?}",
                        t.shape()
                    ),
                ));
            }
            Some(t.as_array().iter().copied().collect())
        }
        None => None,
    };
    let (text, name) = (model_json.to_owned(), element.to_owned());
    let data = run_detached(py, move || {
        let law = element_law(&text, &name)?;
        let mut data: Vec<Vec<f64>> = vec![Vec::with_capacity(3 * n)];
        for (_, w) in DETAILS {
            data.push(Vec::with_capacity(2 * w * n));
        }
        let mut out = WheelsetForces::default();
        for i in 0..n {
            let s = WheelsetState::from_array([
                x[6 * i],
                x[6 * i + 1],
                x[6 * i + 2],
                x[6 * i + 3],
                x[6 * i + 4],
                x[6 * i + 5],
            ]);
            let inputs = match &t {
                Some(t) => TrackInputs {
                    alignment: t[4 * i],
                    alignment_rate: t[4 * i + 1],
                    cross_level: t[4 * i + 2],
                    gauge: t[4 * i + 3],
                },
                None => TrackInputs::default(),
            };
            law.forces(&s, speed, &inputs, &mut out)?;
            push(&out, &mut data);
        }
        Ok::<_, CoreError>(data)
    })?;
    let dict = PyDict::new(py);
    let mut it = data.into_iter();
    let g = it.next().unwrap_or_default();
    dict.set_item("generalised", PyArray1::from_vec(py, g).reshape([n, 3])?)?;
    for ((key, w), v) in DETAILS.iter().zip(it) {
        let a = PyArray1::from_vec(py, v);
        if *w == 1 {
            dict.set_item(*key, a.reshape([n, 2])?)?;
        } else {
            dict.set_item(*key, a.reshape([n, 2, *w])?)?;
        }
    }
    Ok(dict)
}

/// The geometry numbers of the linear element from constraint functions (JSON of the element's
/// `geometry` table) at amplitude (or RMS) `amplitude` \[m\]: (conicity \[-\], gravitational
/// stiffness \[N/m\], contact-angle slope \[rad/m\], roll slope \[rad/m\]).
#[pyfunction]
fn wheel_rail_geometry_gains(
    py: Python<'_>,
    geometry_json: &str,
    amplitude: f64,
    excitation: &str,
) -> PyResult<(f64, f64, f64, f64)> {
    let (text, exc) = (geometry_json.to_owned(), excitation.to_owned());
    run_detached(py, move || {
        let g: ConstraintFunctions = serde_json::from_str(&text)
            .map_err(|e| CoreError::InvalidModel(format!("cannot read the geometry table: {e}")))?;
        g.validate_table("geometry")?;
        let excitation = match exc.as_str() {
            "sinusoidal" => Excitation::Sinusoidal,
            "gaussian" => Excitation::Gaussian,
            _ => {
                return Err(CoreError::InvalidModel(format!(
                    "excitation must be 'sinusoidal' or 'gaussian', got {exc:?}"
                )))
            }
        };
        let r = geometry_gains(&g, excitation, amplitude)?;
        Ok((
            r.conicity,
            r.gravitational_stiffness,
            r.contact_angle_slope,
            r.roll_slope,
        ))
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wheel_rail_forces, m)?)?;
    m.add_function(wrap_pyfunction!(wheel_rail_geometry_gains, m)?)?;
    Ok(())
}
