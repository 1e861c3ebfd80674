//! Bindings of `freightdyn_contact::{profile, geometry}`: profile reading, designed profiles,
//! smoothing, the constraint table and the quasi-linear functions. Conversion only.

use crate::errors::{run_cancellable, run_detached};
use freightdyn_contact::geometry::{
    quasilinear, ElasticOptions, ElasticState, Geometry, SampledProfile, SearchOptions, Track,
};
use freightdyn_contact::profile::spline::Smoothing;
use freightdyn_contact::profile::{self, Format, MirrorZ, Profile, ProfileKind, ReadOptions};
use freightdyn_contact::ContactError;
use freightdyn_contact::Elastic;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

fn kind_of(kind: Option<&str>) -> Result<Option<ProfileKind>, ContactError> {
    match kind.map(|k| k.to_ascii_lowercase()) {
        None => Ok(None),
        Some(k) if k == "wheel" => Ok(Some(ProfileKind::Wheel)),
        Some(k) if k == "rail" => Ok(Some(ProfileKind::Rail)),
        Some(k) => Err(ContactError::InvalidChoice {
            name: "kind",
            value: k,
            expected: "'wheel' or 'rail'",
        }),
    }
}

fn options(
    length_unit: f64,
    mirror_y: bool,
    mirror_z: &str,
    canted: bool,
) -> Result<ReadOptions, ContactError> {
    let mz = match mirror_z.to_ascii_lowercase().as_str() {
        "auto" => MirrorZ::Auto,
        "yes" | "true" => MirrorZ::Yes,
        "no" | "false" => MirrorZ::No,
        _ => {
            return Err(ContactError::InvalidChoice {
                name: "mirror_z",
                value: mirror_z.to_string(),
                expected: "'auto', 'yes' or 'no'",
            })
        }
    };
    Ok(ReadOptions {
        length_unit,
        mirror_y,
        mirror_z: mz,
        canted,
        ..ReadOptions::default()
    })
}

fn profile_dict<'py>(py: Python<'py>, p: Profile) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", p.name.clone())?;
    d.set_item("kind", p.kind.name())?;
    d.set_item("canted", p.canted)?;
    d.set_item("flange_back", p.flange_back)?;
    let lines: Vec<i64> = p.lines.iter().map(|&l| l as i64).collect();
    d.set_item("lines", lines.into_pyarray(py))?;
    d.set_item("y", p.y.into_pyarray(py))?;
    d.set_item("z", p.z.into_pyarray(py))?;
    Ok(d)
}

/// Read a profile file (format by extension); returns a dict (name, kind, y, z \[m\], lines, ...).
#[pyfunction]
#[pyo3(signature = (path, *, kind=None, length_unit=1e-3, mirror_y=false, mirror_z="auto", canted=false))]
fn profile_read<'py>(
    py: Python<'py>,
    path: PathBuf,
    kind: Option<&str>,
    length_unit: f64,
    mirror_y: bool,
    mirror_z: &str,
    canted: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = kind.map(str::to_string);
    let mirror_z = mirror_z.to_string();
    let p = run_detached(py, move || {
        let o = options(length_unit, mirror_y, &mirror_z, canted)?;
        profile::read_path(&path, kind_of(kind.as_deref())?, &o)
    })?;
    profile_dict(py, p)
}

/// Parse profile text in `format` ("csv", "simpack", "ban", "whl").
#[pyfunction]
#[pyo3(signature = (text, *, format, name="profile", kind=None, length_unit=1e-3, mirror_y=false, mirror_z="auto", canted=false))]
#[allow(clippy::too_many_arguments)]
fn profile_parse<'py>(
    py: Python<'py>,
    text: String,
    format: &str,
    name: &str,
    kind: Option<&str>,
    length_unit: f64,
    mirror_y: bool,
    mirror_z: &str,
    canted: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (format, kind, name, mirror_z) = (
        format.to_ascii_lowercase(),
        kind.map(str::to_string),
        name.to_string(),
        mirror_z.to_string(),
    );
    let p = run_detached(py, move || {
        let f = match format.as_str() {
            "csv" | "table" => Format::Csv,
            "simpack" | "prr" | "prw" => Format::Simpack,
            "ban" | "miniprof_ban" => Format::MiniprofBan,
            "whl" | "miniprof_whl" => Format::MiniprofWhl,
            _ => {
                return Err(ContactError::InvalidProfile(format!(
                    "unknown format '{format}'"
                )))
            }
        };
        let o = options(length_unit, mirror_y, &mirror_z, canted)?;
        profile::read_str(&text, &name, f, kind_of(kind.as_deref())?, &o)
    })?;
    profile_dict(py, p)
}

/// A built-in designed profile by name.
#[pyfunction]
fn profile_builtin<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    let name = name.to_string();
    let p = run_detached(py, move || profile::builtin(&name))?;
    profile_dict(py, p)
}

/// Names and descriptions of the built-in profiles.
#[pyfunction]
fn profile_builtin_names() -> Vec<(String, String)> {
    profile::builtin_names()
        .into_iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

fn smoothing(
    method: &str,
    smoothing: f64,
    segment: f64,
    penalty: f64,
) -> Result<Smoothing, ContactError> {
    match method.to_ascii_lowercase().as_str() {
        "spline" | "cubic" => Ok(Smoothing::CubicSpline { lambda: smoothing }),
        "quartic" | "polynomial" => Ok(Smoothing::Quartic { segment, penalty }),
        _ => Err(ContactError::InvalidChoice {
            name: "method",
            value: method.to_string(),
            expected: "'spline' or 'quartic'",
        }),
    }
}

fn build(kind: ProfileKind, name: &str, y: Vec<f64>, z: Vec<f64>) -> Result<Profile, ContactError> {
    Profile::new(kind, name, y, z, None)
}

/// Smooth a profile and tabulate it as a function of y: dict(y, z, slope, second_derivative, curvature).
#[pyfunction]
#[pyo3(signature = (y, z, *, kind, method="spline", smoothing=0.0, segment=0.002, penalty=1e-6, step=5e-5))]
#[allow(clippy::too_many_arguments)]
fn profile_smooth<'py>(
    py: Python<'py>,
    y: PyReadonlyArray1<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    kind: &str,
    method: &str,
    smoothing: f64,
    segment: f64,
    penalty: f64,
    step: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (y, z) = (y.as_array().to_vec(), z.as_array().to_vec());
    let (kind, method) = (kind.to_string(), method.to_string());
    let s = run_detached(py, move || {
        let k = kind_of(Some(&kind))?.unwrap_or(ProfileKind::Rail);
        let p = build(k, "profile", y, z)?;
        SampledProfile::new(
            &p,
            &self::smoothing(&method, smoothing, segment, penalty)?,
            step,
        )
    })?;
    let d = PyDict::new(py);
    let ys: Vec<f64> = (0..s.z.len()).map(|i| s.node(i)).collect();
    let curv: Vec<f64> = ys.iter().map(|&v| s.curvature(v)).collect();
    d.set_item("y", ys.into_pyarray(py))?;
    d.set_item("z", s.z.clone().into_pyarray(py))?;
    d.set_item("slope", s.dz.clone().into_pyarray(py))?;
    d.set_item("second_derivative", s.ddz.clone().into_pyarray(py))?;
    d.set_item("curvature", curv.into_pyarray(py))?;
    Ok(d)
}

type WheelArg<'py> = (
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    Option<f64>,
);
type RailArg<'py> = (PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>, bool);

/// The constraint table of a wheelset on a track at lateral displacements `ys` \[m\]; returns a dict
/// of numpy columns (SI) plus scalars (see `freightdyn.geometry`). With `wheel_load` \[N\] the
/// elastic contact reference points are added as `elastic_*` columns.
#[pyfunction]
#[pyo3(signature = (*, wheel_left, wheel_right, rail_left, rail_right, ys, gauge, gauge_height, cant, flange_back_distance, nominal_radius, method="spline", smoothing=0.0, segment=0.002, penalty=1e-6, step=5e-5, two_point_tolerance=1e-5, jump_threshold=2e-3, yaw=0.0, classical_kinematics=false, wheel_load=None, young_modulus=2.1e11, poisson_ratio=0.28, patch_separation=8e-3))]
#[allow(clippy::too_many_arguments)]
fn geometry_table<'py>(
    py: Python<'py>,
    wheel_left: WheelArg<'py>,
    wheel_right: WheelArg<'py>,
    rail_left: RailArg<'py>,
    rail_right: RailArg<'py>,
    ys: PyReadonlyArray1<'py, f64>,
    gauge: f64,
    gauge_height: f64,
    cant: f64,
    flange_back_distance: f64,
    nominal_radius: f64,
    method: &str,
    smoothing: f64,
    segment: f64,
    penalty: f64,
    step: f64,
    two_point_tolerance: f64,
    jump_threshold: f64,
    yaw: f64,
    classical_kinematics: bool,
    wheel_load: Option<f64>,
    young_modulus: f64,
    poisson_ratio: f64,
    patch_separation: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let wl = (
        wheel_left.0.as_array().to_vec(),
        wheel_left.1.as_array().to_vec(),
        wheel_left.2,
    );
    let wr = (
        wheel_right.0.as_array().to_vec(),
        wheel_right.1.as_array().to_vec(),
        wheel_right.2,
    );
    let rl = (
        rail_left.0.as_array().to_vec(),
        rail_left.1.as_array().to_vec(),
        rail_left.2,
    );
    let rr = (
        rail_right.0.as_array().to_vec(),
        rail_right.1.as_array().to_vec(),
        rail_right.2,
    );
    let ys = ys.as_array().to_vec();
    let method = method.to_string();
    let (t, place, z0, elastic) = run_cancellable(py, move || {
        let wheel = |name: &str,
                     (y, z, fb): (Vec<f64>, Vec<f64>, Option<f64>)|
         -> Result<Profile, ContactError> {
            let mut p = build(ProfileKind::Wheel, name, y, z)?;
            p.flange_back = fb;
            Ok(p)
        };
        let rail =
            |name: &str, (y, z, c): (Vec<f64>, Vec<f64>, bool)| -> Result<Profile, ContactError> {
                let mut p = build(ProfileKind::Rail, name, y, z)?;
                p.canted = c;
                Ok(p)
            };
        let track = Track {
            gauge,
            gauge_height,
            cant,
            flange_back_distance,
            nominal_radius,
        };
        for (n, v) in [
            ("two_point_tolerance", two_point_tolerance),
            ("jump_threshold", jump_threshold),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ContactError::InvalidInput {
                    name: n,
                    value: v,
                    reason: "must be finite and > 0",
                });
            }
        }
        let opts = SearchOptions {
            smoothing: self::smoothing(&method, smoothing, segment, penalty)?,
            step,
            two_point_tolerance,
            jump_threshold,
            classical_kinematics,
            ..SearchOptions::default()
        };
        let g = Geometry::new(
            &wheel("wheel_left", wl)?,
            &wheel("wheel_right", wr)?,
            &rail("rail_left", rl)?,
            &rail("rail_right", rr)?,
            &track,
            &opts,
        )?
        .with_yaw(yaw)?;
        let elastic = match wheel_load {
            Some(load) => {
                let m = Elastic::new(young_modulus, poisson_ratio)?;
                let eo = ElasticOptions {
                    wheel_load: load,
                    wheel: m,
                    rail: m,
                    patch_separation,
                };
                Some(g.table_elastic(&ys, &eo)?)
            }
            None => None,
        };
        Ok::<_, ContactError>((g.table(&ys)?, g.placement(), g.z_reference(), elastic))
    })?;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&freightdyn_contact::geometry::ContactState) -> f64| -> Vec<f64> {
        t.states.iter().map(f).collect()
    };
    macro_rules! put {
        ($name:expr, $v:expr) => {
            d.set_item($name, $v.into_pyarray(py))?
        };
    }
    put!("y", t.y.clone());
    put!("roll", t.roll.clone());
    put!("rise", t.rise.clone());
    put!("z_axle", col(&|s| s.z_axle));
    for (side, pick) in [("left", 0usize), ("right", 1usize)] {
        let g = |s: &freightdyn_contact::geometry::ContactState| {
            if pick == 0 {
                s.left
            } else {
                s.right
            }
        };
        put!(format!("r_{side}"), col(&|s| g(s).radius));
        put!(format!("delta_{side}"), col(&|s| g(s).angle));
        put!(format!("wheel_contact_y_{side}"), col(&|s| g(s).wheel_y));
        put!(format!("wheel_contact_z_{side}"), col(&|s| g(s).wheel_z));
        put!(format!("rail_contact_y_{side}"), col(&|s| g(s).rail_y));
        put!(format!("rail_contact_z_{side}"), col(&|s| g(s).rail_z));
        put!(
            format!("rail_contact_height_{side}"),
            col(&|s| g(s).rail_height)
        );
        put!(format!("track_contact_y_{side}"), col(&|s| g(s).track_y));
        put!(
            format!("wheel_curvature_{side}"),
            col(&|s| g(s).wheel_curvature_lateral)
        );
        put!(
            format!("wheel_curvature_rolling_{side}"),
            col(&|s| g(s).wheel_curvature_rolling)
        );
        put!(
            format!("rail_curvature_{side}"),
            col(&|s| g(s).rail_curvature_lateral)
        );
        put!(
            format!("second_wheel_contact_y_{side}"),
            col(&|s| g(s).second_wheel_y)
        );
        let n: Vec<i64> = t.states.iter().map(|s| g(s).n_contacts as i64).collect();
        put!(format!("n_contacts_{side}"), n);
        put!(format!("wheel_contact_x_{side}"), col(&|s| g(s).wheel_x));
        put!(format!("track_contact_x_{side}"), col(&|s| g(s).track_x));
    }
    if let Some(el) = &elastic {
        let ecol = |f: &dyn Fn(&ElasticState) -> f64| -> Vec<f64> { el.iter().map(f).collect() };
        put!("elastic_roll", ecol(&|s| s.roll));
        put!("elastic_z_axle", ecol(&|s| s.z_axle));
        for (side, pick) in [("left", 0usize), ("right", 1usize)] {
            let g = |s: &ElasticState| if pick == 0 { s.left } else { s.right };
            put!(format!("elastic_r_{side}"), ecol(&|s| g(s).radius));
            put!(format!("elastic_delta_{side}"), ecol(&|s| g(s).angle));
            put!(
                format!("elastic_wheel_contact_y_{side}"),
                ecol(&|s| g(s).wheel_y)
            );
            put!(
                format!("elastic_wheel_contact_z_{side}"),
                ecol(&|s| g(s).wheel_z)
            );
            put!(
                format!("elastic_rail_contact_y_{side}"),
                ecol(&|s| g(s).rail_y)
            );
            put!(
                format!("elastic_rail_contact_z_{side}"),
                ecol(&|s| g(s).rail_z)
            );
            put!(
                format!("elastic_track_contact_y_{side}"),
                ecol(&|s| g(s).track_y)
            );
            put!(format!("elastic_approach_{side}"), ecol(&|s| g(s).approach));
            put!(
                format!("elastic_normal_approach_{side}"),
                ecol(&|s| g(s).normal_approach)
            );
            put!(
                format!("elastic_normal_force_{side}"),
                ecol(&|s| g(s).normal_force)
            );
            put!(format!("elastic_patch_width_{side}"), ecol(&|s| g(s).width));
            let n: Vec<i64> = el.iter().map(|s| g(s).n_patches as i64).collect();
            put!(format!("elastic_n_patches_{side}"), n);
        }
    }
    put!("delta_r", t.delta_r.clone());
    put!("delta_angle_difference", t.delta_angle_difference.clone());
    put!("conicity_local", t.conicity_local.clone());
    put!("conicity_secant", t.conicity_secant.clone());
    put!(
        "gravitational_force_per_load",
        t.gravitational_force_per_load.clone()
    );
    put!(
        "gravitational_stiffness_lateral",
        t.gravitational_stiffness_lateral.clone()
    );
    put!(
        "gravitational_stiffness_yaw",
        t.gravitational_stiffness_yaw.clone()
    );
    put!("jump_left", t.jump_left.clone());
    put!("jump_right", t.jump_right.clone());
    d.set_item("rolling_line_offset", t.rolling_line_offset)?;
    d.set_item("z_reference", z0)?;
    d.set_item("placement", place.to_vec())?;
    Ok(d)
}

fn table_args(y: PyReadonlyArray1<'_, f64>, f: PyReadonlyArray1<'_, f64>) -> (Vec<f64>, Vec<f64>) {
    (y.as_array().to_vec(), f.as_array().to_vec())
}

/// Sinusoidal-input describing function N(A) of a tabulated f(y).
#[pyfunction]
#[pyo3(signature = (y, f, *, amplitude))]
fn describing_function_sinusoidal(
    py: Python<'_>,
    y: PyReadonlyArray1<'_, f64>,
    f: PyReadonlyArray1<'_, f64>,
    amplitude: f64,
) -> PyResult<f64> {
    let (y, f) = table_args(y, f);
    run_detached(py, move || quasilinear::sinusoidal_df(&y, &f, amplitude))
}

/// Gaussian-input describing function N(σ) of a tabulated f(y).
#[pyfunction]
#[pyo3(signature = (y, f, *, sigma))]
fn describing_function_gaussian(
    py: Python<'_>,
    y: PyReadonlyArray1<'_, f64>,
    f: PyReadonlyArray1<'_, f64>,
    sigma: f64,
) -> PyResult<f64> {
    let (y, f) = table_args(y, f);
    run_detached(py, move || quasilinear::gaussian_df(&y, &f, sigma))
}

/// Equivalent conicity by harmonic linearisation of a tabulated Δr(y).
#[pyfunction]
#[pyo3(signature = (y, delta_r, *, amplitude))]
fn conicity_harmonic(
    py: Python<'_>,
    y: PyReadonlyArray1<'_, f64>,
    delta_r: PyReadonlyArray1<'_, f64>,
    amplitude: f64,
) -> PyResult<f64> {
    let (y, f) = table_args(y, delta_r);
    run_detached(py, move || {
        quasilinear::harmonic_conicity(&y, &f, amplitude)
    })
}

/// Equivalent conicity by the EN 15302 integration of a tabulated Δr(y).
#[pyfunction]
#[pyo3(signature = (y, delta_r, *, amplitude, half_contact_distance, nominal_radius))]
fn conicity_en15302(
    py: Python<'_>,
    y: PyReadonlyArray1<'_, f64>,
    delta_r: PyReadonlyArray1<'_, f64>,
    amplitude: f64,
    half_contact_distance: f64,
    nominal_radius: f64,
) -> PyResult<f64> {
    let (y, f) = table_args(y, delta_r);
    run_detached(py, move || {
        quasilinear::en15302_conicity(&y, &f, amplitude, half_contact_distance, nominal_radius)
    })
}

/// Add this module's functions to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(profile_read, m)?)?;
    m.add_function(wrap_pyfunction!(profile_parse, m)?)?;
    m.add_function(wrap_pyfunction!(profile_builtin, m)?)?;
    m.add_function(wrap_pyfunction!(profile_builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(profile_smooth, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_table, m)?)?;
    m.add_function(wrap_pyfunction!(describing_function_sinusoidal, m)?)?;
    m.add_function(wrap_pyfunction!(describing_function_gaussian, m)?)?;
    m.add_function(wrap_pyfunction!(conicity_harmonic, m)?)?;
    m.add_function(wrap_pyfunction!(conicity_en15302, m)?)?;
    Ok(())
}
