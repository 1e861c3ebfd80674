//! Wheel/rail contact geometry through the C ABI: build a constraint table from profile point
//! arrays, then query it by lateral displacement (linear interpolation between rows), for use inside
//! other simulators.
//!
//! Profiles are given in freightdyn's canonical right-side frame (see `docs/conventions.md` and the
//! Rust `freightdyn_contact::profile` docs): metres, y towards the field side, z down, wheel z =
//! radius increase over the nominal radius; the left wheel/rail are the mirror images.

use crate::{contact_failure, guard, non_null, Failure, FD_ERR_INVALID_INPUT};
use freightdyn_contact::geometry::{grid, ConstraintTable, Geometry, SearchOptions, Track};
use freightdyn_contact::profile::{Profile, ProfileKind};
use std::ffi::c_int;

/// One profile as point arrays.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdProfilePoints {
    /// Lateral coordinates \[m\] (`n` values).
    pub y: *const f64,
    /// Vertical coordinates \[m\] (`n` values).
    pub z: *const f64,
    /// Number of points.
    pub n: usize,
    /// Wheels: lateral position of the flange back in profile coordinates \[m\]; NaN = the profile's
    /// innermost point. Ignored for rails.
    pub flange_back: f64,
    /// Rails: 1 when the cant is already in the profile, 0 when not (other values are refused).
    /// Ignored for wheels.
    pub canted: c_int,
}

/// Track and wheelset dimensions \[m, rad\] (see `freightdyn_contact::geometry::Track`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdTrack {
    /// Gauge between the gauge points \[m\].
    pub gauge: f64,
    /// Depth of the gauge points below the top of rail \[m\].
    pub gauge_height: f64,
    /// Rail inclination towards the track centre \[rad\].
    pub cant: f64,
    /// Flange-back distance \[m\].
    pub flange_back_distance: f64,
    /// Nominal wheel radius \[m\].
    pub nominal_radius: f64,
}

/// Constraint functions at one lateral displacement (SI units, signs of `docs/conventions.md`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct FdGeometryPoint {
    /// Lateral displacement \[m\].
    pub y: f64,
    /// Roll \[rad\].
    pub roll: f64,
    /// Rise of the axle over its centred position \[m\].
    pub rise: f64,
    /// Left rolling radius \[m\].
    pub r_left: f64,
    /// Right rolling radius \[m\].
    pub r_right: f64,
    /// Left contact angle \[rad\].
    pub delta_left: f64,
    /// Right contact angle \[rad\].
    pub delta_right: f64,
    /// Contact position on the left wheel profile \[m\].
    pub wheel_contact_y_left: f64,
    /// Contact position on the right wheel profile \[m\].
    pub wheel_contact_y_right: f64,
    /// Contact position on the left rail profile \[m\].
    pub rail_contact_y_left: f64,
    /// Contact position on the right rail profile \[m\].
    pub rail_contact_y_right: f64,
    /// Left wheel lateral curvature \[1/m\] (Hertz sign).
    pub wheel_curvature_left: f64,
    /// Right wheel lateral curvature \[1/m\].
    pub wheel_curvature_right: f64,
    /// Left rail lateral curvature \[1/m\].
    pub rail_curvature_left: f64,
    /// Right rail lateral curvature \[1/m\].
    pub rail_curvature_right: f64,
    /// r_R − r_L \[m\].
    pub delta_r: f64,
    /// Lateral gravitational force per axle load \[-\].
    pub gravitational_force_per_load: f64,
}

/// An opaque constraint table (create with [`fd_geometry_table_new`], free with
/// [`fd_geometry_table_free`]).
pub struct FdGeometryTable {
    rows: Vec<FdGeometryPoint>,
}

fn point_of(t: &ConstraintTable, i: usize) -> FdGeometryPoint {
    let s = &t.states[i];
    FdGeometryPoint {
        y: t.y[i],
        roll: t.roll[i],
        rise: t.rise[i],
        r_left: s.left.radius,
        r_right: s.right.radius,
        delta_left: s.left.angle,
        delta_right: s.right.angle,
        wheel_contact_y_left: s.left.wheel_y,
        wheel_contact_y_right: s.right.wheel_y,
        rail_contact_y_left: s.left.rail_y,
        rail_contact_y_right: s.right.rail_y,
        wheel_curvature_left: s.left.wheel_curvature_lateral,
        wheel_curvature_right: s.right.wheel_curvature_lateral,
        rail_curvature_left: s.left.rail_curvature_lateral,
        rail_curvature_right: s.right.rail_curvature_lateral,
        delta_r: t.delta_r[i],
        gravitational_force_per_load: t.gravitational_force_per_load[i],
    }
}

/// # Safety
/// `p` must point to a readable `FdProfilePoints` whose arrays hold `n` values.
pub(crate) unsafe fn profile(
    p: *const FdProfilePoints,
    kind: ProfileKind,
    name: &str,
) -> Result<Profile, Failure> {
    non_null(p, name)?;
    // SAFETY: checked non-null; the caller guarantees validity.
    let p = unsafe { *p };
    non_null(p.y, "y")?;
    non_null(p.z, "z")?;
    if p.n > 10_000_000 {
        return Err(Failure(
            FD_ERR_INVALID_INPUT,
            format!("{name}: implausible point count {}", p.n),
        ));
    }
    // SAFETY: the caller guarantees `n` readable values behind each non-null pointer.
    let (y, z) = unsafe {
        (
            std::slice::from_raw_parts(p.y, p.n).to_vec(),
            std::slice::from_raw_parts(p.z, p.n).to_vec(),
        )
    };
    let mut prof = Profile::new(kind, name, y, z, None).map_err(contact_failure)?;
    if kind == ProfileKind::Wheel && p.flange_back.is_finite() {
        prof.flange_back = Some(p.flange_back);
    }
    if kind == ProfileKind::Rail {
        prof.canted = crate::flag("canted", p.canted, "0 upright rail, 1 cant in the profile")?;
    }
    Ok(prof)
}

/// Build the constraint table for displacements `y_min`, `y_min + y_step`, … ≤ `y_max` \[m\].
///
/// Returns FD_OK (and `*out` = a new table), FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT,
/// FD_ERR_INVALID_PROFILE (the message names the point), FD_ERR_CONTACT_NOT_FOUND,
/// FD_ERR_CONVERGENCE or FD_ERR_INTERNAL.
///
/// # Safety
/// Every pointer must be NULL (reported) or valid: the profiles' arrays hold `n` values, `track`
/// is readable and `out` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_geometry_table_new(
    wheel_left: *const FdProfilePoints,
    wheel_right: *const FdProfilePoints,
    rail_left: *const FdProfilePoints,
    rail_right: *const FdProfilePoints,
    track: *const FdTrack,
    y_min: f64,
    y_max: f64,
    y_step: f64,
    out: *mut *mut FdGeometryTable,
) -> c_int {
    // SAFETY: the same contract.
    unsafe {
        fd_geometry_table_new_options(
            wheel_left,
            wheel_right,
            rail_left,
            rail_right,
            track,
            y_min,
            y_max,
            y_step,
            0.0,
            0,
            out,
        )
    }
}

/// [`fd_geometry_table_new`] for a yawed wheelset and/or the classical kinematics: `yaw` \[rad\]
/// (|yaw| ≤ 0.1, positive turns the front to the right); `classical_kinematics` 1 uses the
/// small-angle constraint relations in which the roll moves the wheel points only vertically
/// (docs/validation/geometry.md). Same return codes.
///
/// # Safety
/// As [`fd_geometry_table_new`].
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fd_geometry_table_new_options(
    wheel_left: *const FdProfilePoints,
    wheel_right: *const FdProfilePoints,
    rail_left: *const FdProfilePoints,
    rail_right: *const FdProfilePoints,
    track: *const FdTrack,
    y_min: f64,
    y_max: f64,
    y_step: f64,
    yaw: f64,
    classical_kinematics: c_int,
    out: *mut *mut FdGeometryTable,
) -> c_int {
    guard(|| {
        non_null(track, "track")?;
        non_null(out, "out")?;
        // SAFETY: per the function's contract.
        let (wl, wr, rl, rr) = unsafe {
            (
                profile(wheel_left, ProfileKind::Wheel, "wheel_left")?,
                profile(wheel_right, ProfileKind::Wheel, "wheel_right")?,
                profile(rail_left, ProfileKind::Rail, "rail_left")?,
                profile(rail_right, ProfileKind::Rail, "rail_right")?,
            )
        };
        // SAFETY: checked non-null above.
        let t = unsafe { *track };
        let track = Track {
            gauge: t.gauge,
            gauge_height: t.gauge_height,
            cant: t.cant,
            flange_back_distance: t.flange_back_distance,
            nominal_radius: t.nominal_radius,
        };
        let ys = grid(y_min, y_max, y_step).map_err(contact_failure)?;
        let opts = SearchOptions {
            classical_kinematics: crate::flag(
                "classical_kinematics",
                classical_kinematics,
                "0 exact rotation, 1 small-angle relations",
            )?,
            ..SearchOptions::default()
        };
        let g = Geometry::new(&wl, &wr, &rl, &rr, &track, &opts)
            .and_then(|g| g.with_yaw(yaw))
            .map_err(contact_failure)?;
        let table = g.table(&ys).map_err(contact_failure)?;
        let rows = (0..table.len()).map(|i| point_of(&table, i)).collect();
        let boxed = Box::new(FdGeometryTable { rows });
        // SAFETY: `out` checked non-null and writable per the contract.
        unsafe { *out = Box::into_raw(boxed) };
        Ok(())
    })
}

/// Constraint functions at displacement `y` \[m\], linearly interpolated between the table rows
/// (a contact jump between two rows is interpolated across). FD_ERR_INVALID_INPUT when `y` is NaN
/// or outside the table.
///
/// # Safety
/// `table` must come from [`fd_geometry_table_new`] and not be freed; `out` must be writable.
#[no_mangle]
pub unsafe extern "C" fn fd_geometry_table_query(
    table: *const FdGeometryTable,
    y: f64,
    out: *mut FdGeometryPoint,
) -> c_int {
    guard(|| {
        non_null(table, "table")?;
        non_null(out, "out")?;
        // SAFETY: per the contract.
        let t = unsafe { &*table };
        let n = t.rows.len();
        if n == 0 {
            return Err(Failure(
                FD_ERR_INVALID_INPUT,
                "the table has no rows".into(),
            ));
        }
        let (lo, hi) = (t.rows[0].y, t.rows[n - 1].y);
        if !(y >= lo && y <= hi) {
            return Err(Failure(
                FD_ERR_INVALID_INPUT,
                format!("y = {y} m is outside the table {lo}..{hi} m"),
            ));
        }
        let p = if n == 1 {
            t.rows[0]
        } else {
            let k = t.rows.partition_point(|r| r.y <= y).clamp(1, n - 1);
            let (a, b) = (&t.rows[k - 1], &t.rows[k]);
            let w = (y - a.y) / (b.y - a.y);
            let l = |u: f64, v: f64| u + w * (v - u);
            FdGeometryPoint {
                y,
                roll: l(a.roll, b.roll),
                rise: l(a.rise, b.rise),
                r_left: l(a.r_left, b.r_left),
                r_right: l(a.r_right, b.r_right),
                delta_left: l(a.delta_left, b.delta_left),
                delta_right: l(a.delta_right, b.delta_right),
                wheel_contact_y_left: l(a.wheel_contact_y_left, b.wheel_contact_y_left),
                wheel_contact_y_right: l(a.wheel_contact_y_right, b.wheel_contact_y_right),
                rail_contact_y_left: l(a.rail_contact_y_left, b.rail_contact_y_left),
                rail_contact_y_right: l(a.rail_contact_y_right, b.rail_contact_y_right),
                wheel_curvature_left: l(a.wheel_curvature_left, b.wheel_curvature_left),
                wheel_curvature_right: l(a.wheel_curvature_right, b.wheel_curvature_right),
                rail_curvature_left: l(a.rail_curvature_left, b.rail_curvature_left),
                rail_curvature_right: l(a.rail_curvature_right, b.rail_curvature_right),
                delta_r: l(a.delta_r, b.delta_r),
                gravitational_force_per_load: l(
                    a.gravitational_force_per_load,
                    b.gravitational_force_per_load,
                ),
            }
        };
        // SAFETY: checked non-null; writable per the contract.
        unsafe { *out = p };
        Ok(())
    })
}

/// Number of rows of a table (0 for NULL).
///
/// # Safety
/// `table` must be NULL or come from [`fd_geometry_table_new`] and not be freed.
#[no_mangle]
pub unsafe extern "C" fn fd_geometry_table_len(table: *const FdGeometryTable) -> usize {
    if table.is_null() {
        return 0;
    }
    // SAFETY: per the contract.
    unsafe { (*table).rows.len() }
}

/// Free a table (NULL is ignored).
///
/// # Safety
/// `table` must be NULL or come from [`fd_geometry_table_new`], and is invalid afterwards.
#[no_mangle]
pub unsafe extern "C" fn fd_geometry_table_free(table: *mut FdGeometryTable) {
    if !table.is_null() {
        // SAFETY: created by Box::into_raw in fd_geometry_table_new.
        drop(unsafe { Box::from_raw(table) });
    }
}
