//! Bindings of `freightdyn_contact::creep`: linear coefficients, FASTSIM, the exact theory,
//! the saturation laws and the creep table. Conversion and error mapping only.

use crate::errors::{run_cancellable, run_detached, to_pyerr};
use freightdyn_contact::creep::exact::{
    exact, exact_kalker_coefficients, exact_kalker_coefficients_extrapolated, ExactInput,
    NormalPressure,
};
use freightdyn_contact::creep::fastsim::{fastsim, FastsimInput, Flexibility, Grid, TractionBound};
use freightdyn_contact::creep::table::{CreepTable, TableSpec, TableTheory};
use freightdyn_contact::creep::{
    creep_coefficients as coefficients, kalker_coefficients, linear_forces, polach,
    shen_hedrick_elkins, CreepForces, CreepMaterial, Creepage, PolachParams,
};
use freightdyn_contact::{ContactError, ErrorKind};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Arrays<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

fn invalid(py: Python<'_>, msg: String) -> PyErr {
    to_pyerr(py, ErrorKind::InvalidInput, msg)
}

fn material(g1: f64, nu1: f64, g2: f64, nu2: f64) -> Result<CreepMaterial, ContactError> {
    CreepMaterial::combine(g1, nu1, g2, nu2)
}

fn creepage(longitudinal: f64, lateral: f64, spin: f64) -> Creepage {
    Creepage {
        longitudinal,
        lateral,
        spin,
    }
}

fn bound_of(py: Python<'_>, name: &str) -> PyResult<TractionBound> {
    match name {
        "elliptic" => Ok(TractionBound::Elliptic),
        "parabolic" => Ok(TractionBound::Parabolic),
        _ => Err(invalid(
            py,
            format!("bound must be 'elliptic' or 'parabolic', got {name:?}"),
        )),
    }
}

fn flexibility_of(py: Python<'_>, name: &str) -> PyResult<Flexibility> {
    match name {
        "three" => Ok(Flexibility::Three),
        "weighted" => Ok(Flexibility::Weighted),
        "blended" => Ok(Flexibility::Blended),
        _ => Err(invalid(
            py,
            format!("flexibility must be 'three', 'weighted' or 'blended', got {name:?}"),
        )),
    }
}

fn pressure_of(py: Python<'_>, name: &str) -> PyResult<NormalPressure> {
    match name {
        "discrete" => Ok(NormalPressure::Discrete),
        "hertz" => Ok(NormalPressure::Hertz),
        _ => Err(invalid(
            py,
            format!("pressure must be 'discrete' or 'hertz', got {name:?}"),
        )),
    }
}

/// Kalker's C11, C22, C23, C33 from Table E.3 (dict of floats).
#[pyfunction]
#[pyo3(signature = (*, a_over_b, poisson_ratio))]
fn creep_kalker_coefficients<'py>(
    py: Python<'py>,
    a_over_b: f64,
    poisson_ratio: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let k = run_detached(py, || kalker_coefficients(a_over_b, poisson_ratio))?;
    let d = PyDict::new(py);
    d.set_item("c11", k.c11)?;
    d.set_item("c22", k.c22)?;
    d.set_item("c23", k.c23)?;
    d.set_item("c33", k.c33)?;
    Ok(d)
}

/// Kalker's coefficients computed by the exact theory at vanishing creepage.
#[pyfunction]
#[pyo3(signature = (*, a_over_b, poisson_ratio, n, extrapolate))]
fn creep_exact_coefficients<'py>(
    py: Python<'py>,
    a_over_b: f64,
    poisson_ratio: f64,
    n: usize,
    extrapolate: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (k, grid) = run_cancellable(py, || {
        if extrapolate {
            exact_kalker_coefficients_extrapolated(a_over_b, poisson_ratio, n)
        } else {
            exact_kalker_coefficients(a_over_b, poisson_ratio, n)
        }
    })?;
    let d = PyDict::new(py);
    d.set_item("c11", k.c11)?;
    d.set_item("c22", k.c22)?;
    d.set_item("c23", k.c23)?;
    d.set_item("c33", k.c33)?;
    d.set_item("nx", grid[0])?;
    d.set_item("ny", grid[1])?;
    Ok(d)
}

/// Combined G, ν and Kalker's difference parameter K of two bodies.
#[pyfunction]
#[pyo3(signature = (*, shear_modulus_1, poisson_ratio_1, shear_modulus_2, poisson_ratio_2))]
fn creep_material<'py>(
    py: Python<'py>,
    shear_modulus_1: f64,
    poisson_ratio_1: f64,
    shear_modulus_2: f64,
    poisson_ratio_2: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = run_detached(py, || {
        material(
            shear_modulus_1,
            poisson_ratio_1,
            shear_modulus_2,
            poisson_ratio_2,
        )
    })?;
    let d = PyDict::new(py);
    d.set_item("shear_modulus", m.shear_modulus)?;
    d.set_item("poisson_ratio", m.poisson_ratio)?;
    d.set_item("difference_parameter", m.difference_parameter)?;
    Ok(d)
}

/// Creep coefficients f11, f22, f23, f33 and the C's used.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (*, a, b, shear_modulus_1, poisson_ratio_1, shear_modulus_2, poisson_ratio_2, scale))]
fn creep_coefficients<'py>(
    py: Python<'py>,
    a: f64,
    b: f64,
    shear_modulus_1: f64,
    poisson_ratio_1: f64,
    shear_modulus_2: f64,
    poisson_ratio_2: f64,
    scale: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let f = run_detached(py, || {
        let m = material(
            shear_modulus_1,
            poisson_ratio_1,
            shear_modulus_2,
            poisson_ratio_2,
        )?;
        coefficients(a, b, &m, scale)
    })?;
    let d = PyDict::new(py);
    d.set_item("f11", f.f11)?;
    d.set_item("f22", f.f22)?;
    d.set_item("f23", f.f23)?;
    d.set_item("f33", f.f33)?;
    d.set_item("c11", f.kalker.c11)?;
    d.set_item("c22", f.kalker.c22)?;
    d.set_item("c23", f.kalker.c23)?;
    d.set_item("c33", f.kalker.c33)?;
    Ok(d)
}

/// FASTSIM for one patch; with `fields` the element arrays too.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (*, a, b, normal_force, friction, shear_modulus_1, poisson_ratio_1, shear_modulus_2, poisson_ratio_2, longitudinal, lateral, spin, nx, ny, bound, flexibility, window, scale, fields))]
fn creep_fastsim<'py>(
    py: Python<'py>,
    a: f64,
    b: f64,
    normal_force: f64,
    friction: f64,
    shear_modulus_1: f64,
    poisson_ratio_1: f64,
    shear_modulus_2: f64,
    poisson_ratio_2: f64,
    longitudinal: f64,
    lateral: f64,
    spin: f64,
    nx: usize,
    ny: usize,
    bound: &str,
    flexibility: &str,
    window: Option<f64>,
    scale: f64,
    fields: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let bound = bound_of(py, bound)?;
    let flexibility = flexibility_of(py, flexibility)?;
    let r = run_detached(py, || {
        let m = material(
            shear_modulus_1,
            poisson_ratio_1,
            shear_modulus_2,
            poisson_ratio_2,
        )?;
        let mut inp = FastsimInput::new(
            a,
            b,
            normal_force,
            friction,
            m,
            creepage(longitudinal, lateral, spin),
        );
        inp.nx = nx;
        inp.ny = ny;
        inp.bound = bound;
        inp.flexibility = flexibility;
        inp.scale = scale;
        inp.grid = match window {
            None => Grid::Strips,
            Some(w) => Grid::Rectangular { window: w },
        };
        fastsim(&inp)
    })?;
    let d = PyDict::new(py);
    d.set_item("fx", r.totals.fx)?;
    d.set_item("fy", r.totals.fy)?;
    d.set_item("mz", r.totals.mz)?;
    d.set_item("slip_area", r.totals.slip_area)?;
    d.set_item("contact_area", r.totals.contact_area)?;
    d.set_item("nx", r.nx)?;
    d.set_item("ny", r.ny)?;
    if fields {
        d.set_item("x", r.x.into_pyarray(py))?;
        d.set_item("y", r.y.into_pyarray(py))?;
        d.set_item("area", r.area.into_pyarray(py))?;
        d.set_item("pn", r.pn.into_pyarray(py))?;
        d.set_item("px", r.px.into_pyarray(py))?;
        d.set_item("py", r.py.into_pyarray(py))?;
        let slip: Vec<bool> = r.slip;
        d.set_item("slip", slip.into_pyarray(py))?;
    }
    Ok(d)
}

/// The exact theory for one Hertzian patch (dict with totals, counts and element arrays).
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (*, a, b, normal_force, friction, shear_modulus_1, poisson_ratio_1, shear_modulus_2, poisson_ratio_2, longitudinal, lateral, spin, nx, ny, window, pressure, tolerance, max_iterations))]
fn creep_exact<'py>(
    py: Python<'py>,
    a: f64,
    b: f64,
    normal_force: f64,
    friction: f64,
    shear_modulus_1: f64,
    poisson_ratio_1: f64,
    shear_modulus_2: f64,
    poisson_ratio_2: f64,
    longitudinal: f64,
    lateral: f64,
    spin: f64,
    nx: usize,
    ny: usize,
    window: Option<f64>,
    pressure: &str,
    tolerance: f64,
    max_iterations: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let pressure = pressure_of(py, pressure)?;
    let r = run_cancellable(py, || {
        let m = material(
            shear_modulus_1,
            poisson_ratio_1,
            shear_modulus_2,
            poisson_ratio_2,
        )?;
        let mut inp = ExactInput::new(
            a,
            b,
            normal_force,
            friction,
            m,
            creepage(longitudinal, lateral, spin),
        );
        inp.nx = nx;
        inp.ny = ny;
        inp.window = window;
        inp.pressure = pressure;
        inp.tolerance = tolerance;
        inp.max_iterations = max_iterations;
        exact(&inp)
    })?;
    let d = PyDict::new(py);
    d.set_item("fx", r.totals.fx)?;
    d.set_item("fy", r.totals.fy)?;
    d.set_item("mz", r.totals.mz)?;
    d.set_item("nx", r.nx)?;
    d.set_item("ny", r.ny)?;
    d.set_item("dx", r.dx)?;
    d.set_item("dy", r.dy)?;
    d.set_item("contact_area", r.totals.contact_area)?;
    d.set_item("adhesion_area", r.totals.adhesion_area)?;
    d.set_item("slip_area", r.totals.slip_area)?;
    d.set_item("approach", r.totals.approach)?;
    d.set_item("normal_iterations", r.totals.normal_iterations)?;
    d.set_item("tangential_iterations", r.totals.tangential_iterations)?;
    d.set_item("outer_iterations", r.totals.outer_iterations)?;
    d.set_item("residual", r.totals.residual)?;
    d.set_item("x", r.x.into_pyarray(py))?;
    d.set_item("y", r.y.into_pyarray(py))?;
    d.set_item("pn", r.pn.into_pyarray(py))?;
    d.set_item("px", r.px.into_pyarray(py))?;
    d.set_item("py", r.py.into_pyarray(py))?;
    d.set_item("sx", r.sx.into_pyarray(py))?;
    d.set_item("sy", r.sy.into_pyarray(py))?;
    d.set_item("state", r.state.into_pyarray(py))?;
    Ok(d)
}

fn copy(py: Python<'_>, name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    a.as_slice().map(|s| s.to_vec()).map_err(|e| {
        invalid(
            py,
            format!("{name} must be a contiguous 1-d float array: {e}"),
        )
    })
}

fn split(forces: Vec<CreepForces>) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut fx = Vec::with_capacity(forces.len());
    let mut fy = Vec::with_capacity(forces.len());
    let mut mz = Vec::with_capacity(forces.len());
    for f in forces {
        fx.push(f.fx);
        fy.push(f.fy);
        mz.push(f.mz);
    }
    (fx, fy, mz)
}

/// Creep forces on the wheel for many creepage triples with one theory ("linear", "fastsim",
/// "exact", "shen-hedrick-elkins" or "polach"); returns (fx, fy, mz) arrays.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (*, theory, a, b, normal_force, friction, shear_modulus_1, poisson_ratio_1, shear_modulus_2, poisson_ratio_2, nx, ny, scale, longitudinal, lateral, spin))]
fn creep_forces_many<'py>(
    py: Python<'py>,
    theory: &str,
    a: f64,
    b: f64,
    normal_force: f64,
    friction: f64,
    shear_modulus_1: f64,
    poisson_ratio_1: f64,
    shear_modulus_2: f64,
    poisson_ratio_2: f64,
    nx: usize,
    ny: usize,
    scale: f64,
    longitudinal: PyReadonlyArray1<'py, f64>,
    lateral: PyReadonlyArray1<'py, f64>,
    spin: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arrays<'py>> {
    let cx = copy(py, "longitudinal", &longitudinal)?;
    let cy = copy(py, "lateral", &lateral)?;
    let cs = copy(py, "spin", &spin)?;
    if cy.len() != cx.len() || cs.len() != cx.len() {
        return Err(invalid(
            py,
            format!(
                "longitudinal, lateral and spin must have one length, got {}, {}, {}",
                cx.len(),
                cy.len(),
                cs.len()
            ),
        ));
    }
    #[derive(Clone, Copy)]
    enum T {
        Linear,
        Fastsim,
        Exact,
        She,
        Polach,
    }
    let t = match theory {
        "linear" => T::Linear,
        "fastsim" => T::Fastsim,
        "exact" => T::Exact,
        "shen-hedrick-elkins" => T::She,
        "polach" => T::Polach,
        _ => {
            return Err(invalid(
                py,
                format!(
                    "theory must be one of linear, fastsim, exact, shen-hedrick-elkins, polach; got {theory:?}"
                ),
            ))
        }
    };
    let forces = run_cancellable(py, || -> Result<Vec<CreepForces>, ContactError> {
        let m = material(
            shear_modulus_1,
            poisson_ratio_1,
            shear_modulus_2,
            poisson_ratio_2,
        )?;
        let f = coefficients(a, b, &m, scale)?;
        let mut out = Vec::with_capacity(cx.len());
        for k in 0..cx.len() {
            freightdyn_contact::cancel::check(k)?;
            let c = creepage(cx[k], cy[k], cs[k]);
            out.push(match t {
                T::Linear => linear_forces(&f, &c),
                T::She => shen_hedrick_elkins(&f, &c, normal_force, friction)?,
                T::Polach => polach(
                    a,
                    b,
                    normal_force,
                    friction,
                    &m,
                    &c,
                    &PolachParams::default(),
                )?,
                T::Fastsim => {
                    let mut inp = FastsimInput::new(a, b, normal_force, friction, m, c);
                    inp.nx = nx;
                    inp.ny = ny;
                    inp.scale = scale;
                    let r = freightdyn_contact::creep::fastsim_totals(&inp)?;
                    CreepForces {
                        fx: r.fx,
                        fy: r.fy,
                        mz: r.mz,
                    }
                }
                T::Exact => {
                    let mut inp = ExactInput::new(a, b, normal_force, friction, m, c);
                    inp.nx = nx;
                    inp.ny = ny;
                    let r = exact(&inp)?;
                    CreepForces {
                        fx: r.totals.fx,
                        fy: r.totals.fy,
                        mz: r.totals.mz,
                    }
                }
            });
        }
        Ok(out)
    })?;
    let (fx, fy, mz) = split(forces);
    Ok((
        fx.into_pyarray(py),
        fy.into_pyarray(py),
        mz.into_pyarray(py),
    ))
}

/// A precomputed creep table in Kalker's similarity variables (see the Rust docs).
#[pyclass(name = "CreepTable", module = "freightdyn._core", frozen)]
struct PyCreepTable {
    table: CreepTable,
}

#[pymethods]
impl PyCreepTable {
    #[new]
    #[pyo3(signature = (*, theory, poisson_ratio, ellipse_ratios, points, range, grid))]
    fn new(
        py: Python<'_>,
        theory: &str,
        poisson_ratio: f64,
        ellipse_ratios: Vec<f64>,
        points: usize,
        range: (f64, f64, f64),
        grid: usize,
    ) -> PyResult<Self> {
        let theory = match theory {
            "fastsim" => TableTheory::Fastsim,
            "exact" => TableTheory::Exact,
            _ => {
                return Err(invalid(
                    py,
                    format!("theory must be 'fastsim' or 'exact', got {theory:?}"),
                ))
            }
        };
        let spec = TableSpec {
            theory,
            poisson_ratio,
            ellipse_ratios,
            points,
            range: [range.0, range.1, range.2],
            grid,
        };
        let table = run_cancellable(py, || CreepTable::build(&spec))?;
        Ok(PyCreepTable { table })
    }

    /// Forces on the wheel (fx, fy, mz arrays) for many creepage triples.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (*, a, b, normal_force, friction, shear_modulus, longitudinal, lateral, spin))]
    fn forces<'py>(
        &self,
        py: Python<'py>,
        a: f64,
        b: f64,
        normal_force: f64,
        friction: f64,
        shear_modulus: f64,
        longitudinal: PyReadonlyArray1<'py, f64>,
        lateral: PyReadonlyArray1<'py, f64>,
        spin: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Arrays<'py>> {
        let cx = copy(py, "longitudinal", &longitudinal)?;
        let cy = copy(py, "lateral", &lateral)?;
        let cs = copy(py, "spin", &spin)?;
        if cy.len() != cx.len() || cs.len() != cx.len() {
            return Err(invalid(
                py,
                "longitudinal, lateral and spin must have one length".into(),
            ));
        }
        let table = &self.table;
        let forces = run_detached(py, || -> Result<Vec<CreepForces>, ContactError> {
            (0..cx.len())
                .map(|k| {
                    table.forces(
                        a,
                        b,
                        normal_force,
                        friction,
                        shear_modulus,
                        &creepage(cx[k], cy[k], cs[k]),
                    )
                })
                .collect()
        })?;
        let (fx, fy, mz) = split(forces);
        Ok((
            fx.into_pyarray(py),
            fy.into_pyarray(py),
            mz.into_pyarray(py),
        ))
    }

    /// Poisson's ratio of the table \[-\].
    #[getter]
    fn poisson_ratio(&self) -> f64 {
        self.table.spec().poisson_ratio
    }
}

/// Add this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(creep_kalker_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(creep_exact_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(creep_material, m)?)?;
    m.add_function(wrap_pyfunction!(creep_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(creep_fastsim, m)?)?;
    m.add_function(wrap_pyfunction!(creep_exact, m)?)?;
    m.add_function(wrap_pyfunction!(creep_forces_many, m)?)?;
    m.add_class::<PyCreepTable>()?;
    Ok(())
}
