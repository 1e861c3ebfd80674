//! Creep forces through the C ABI: Kalker's linear coefficients, the allocation-free FASTSIM,
//! the exact solver and a precomputed creep table, each per contact patch.
//!
//! Thread safety: every function is a pure function of its arguments (no global state), so
//! concurrent calls from several threads are safe; FASTSIM keeps its state on the stack; the
//! exact solver works in a caller-owned workspace ([`fd_exact_workspace_new`],
//! [`fd_exact_with_workspace`]: no allocation once the workspace has seen the grid size; one
//! workspace per thread) or, with [`fd_exact`], in one it allocates per call; a table handle is
//! read-only after [`fd_creep_table_new`] and may be shared between threads.
//! Forces act on the wheel and oppose the creepage (docs/conventions.md).

use crate::{contact_failure, guard, non_null, Failure};
use freightdyn_contact::creep::exact::{exact_with, ExactInput, ExactWorkspace, NormalPressure};
use freightdyn_contact::creep::fastsim::{
    fastsim_totals, FastsimInput, Flexibility, Grid, TractionBound,
};
use freightdyn_contact::creep::table::{CreepTable, TableSpec, TableTheory};
use freightdyn_contact::creep::{creep_coefficients, kalker_coefficients, CreepMaterial, Creepage};
use freightdyn_contact::ContactError;
use std::ffi::c_int;

/// One Hertzian contact patch and its creepages.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdCreepPatch {
    /// Semi-axis along the rolling direction a \[m\].
    pub a: f64,
    /// Lateral semi-axis b \[m\].
    pub b: f64,
    /// Normal force N \[N\], > 0.
    pub normal_force: f64,
    /// Coefficient of friction μ \[-\], >= 0.
    pub friction: f64,
    /// Shear modulus of the wheel G1 \[Pa\] (steel: 82e9).
    pub shear_modulus_1: f64,
    /// Poisson's ratio of the wheel \[-\] (steel: 0.28).
    pub poisson_ratio_1: f64,
    /// Shear modulus of the rail G2 \[Pa\].
    pub shear_modulus_2: f64,
    /// Poisson's ratio of the rail \[-\].
    pub poisson_ratio_2: f64,
    /// Longitudinal creepage ξ \[-\].
    pub longitudinal: f64,
    /// Lateral creepage η \[-\].
    pub lateral: f64,
    /// Spin creepage φ \[1/m\].
    pub spin: f64,
}

/// Forces on the wheel.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct FdCreepForces {
    /// Longitudinal force Fx \[N\].
    pub fx: f64,
    /// Lateral force Fy \[N\].
    pub fy: f64,
    /// Spin moment Mz \[N*m\].
    pub mz: f64,
    /// Area in slip \[m^2\] (0 where the method has no slip area: table).
    pub slip_area: f64,
}

/// Kalker's coefficients and the dimensional creep coefficients of a patch.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct FdCreepCoefficients {
    /// C11 \[-\].
    pub c11: f64,
    /// C22 \[-\].
    pub c22: f64,
    /// C23 = -C32 \[-\].
    pub c23: f64,
    /// C33 \[-\].
    pub c33: f64,
    /// f11 = s G a b C11 \[N\].
    pub f11: f64,
    /// f22 = s G a b C22 \[N\].
    pub f22: f64,
    /// f23 = s G (ab)^(3/2) C23 \[N*m\].
    pub f23: f64,
    /// f33 = s G (ab)^2 C33 \[N*m^2\].
    pub f33: f64,
}

/// Options of [`fd_fastsim`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdFastsimOptions {
    /// Elements per strip (or grid columns), 1..4096.
    pub nx: u32,
    /// Strips (or grid rows), 1..4096.
    pub ny: u32,
    /// 0: elliptic (Hertzian) traction bound, 1: parabolic (other values are refused).
    pub parabolic: c_int,
    /// 0: three flexibilities L1, L2, L3 (Kalker), 1: one weighted flexibility, 2: three
    /// blended into one at larger creepage (Vollebregt 2022, as CONTACT).
    pub flexibility: c_int,
    /// 0 for Kalker's strips; >= 1 for a rectangular grid over \[-w a, w a\] x \[-w b, w b\].
    pub window: f64,
    /// Scale factor on the creep coefficients \[-\] (1 for Kalker's values).
    pub scale: f64,
}

/// Options of [`fd_exact`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdExactOptions {
    /// Grid columns (rolling direction), 5..512.
    pub nx: u32,
    /// Grid rows, 5..512.
    pub ny: u32,
    /// Window factor w >= 1, or 0 for CONTACT's w = max(nx/(nx-4), ny/(ny-4)).
    pub window: f64,
    /// 0: solve the discrete normal problem, 1: Hertz's pressure at element centres (other
    /// values are refused).
    pub hertz_pressure: c_int,
    /// Relative tolerance (e.g. 1e-7).
    pub tolerance: f64,
    /// Largest number of Gauss-Seidel sweeps (e.g. 2000).
    pub max_iterations: u32,
}

/// Extra outputs of [`fd_exact`].
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct FdExactInfo {
    /// Contact area \[m^2\].
    pub contact_area: f64,
    /// Adhesion area \[m^2\].
    pub adhesion_area: f64,
    /// Approach of the bodies \[m\].
    pub approach: f64,
    /// Last relative traction change \[-\].
    pub residual: f64,
    /// Gauss-Seidel sweeps used.
    pub tangential_iterations: u32,
    /// Normal-problem iterations used.
    pub normal_iterations: u32,
}

/// Opaque, read-only creep table (see [`fd_creep_table_new`]).
pub struct FdCreepTable {
    table: CreepTable,
}

fn material(p: &FdCreepPatch) -> Result<CreepMaterial, Failure> {
    CreepMaterial::combine(
        p.shear_modulus_1,
        p.poisson_ratio_1,
        p.shear_modulus_2,
        p.poisson_ratio_2,
    )
    .map_err(contact_failure)
}

fn creepage(p: &FdCreepPatch) -> Creepage {
    Creepage {
        longitudinal: p.longitudinal,
        lateral: p.lateral,
        spin: p.spin,
    }
}

/// Kalker's coefficients (Table E.3 with interpolation and slender-ellipse asymptotes) and the
/// creep coefficients of the patch (creepages ignored), times `scale`.
///
/// Returns FD_OK, FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT or FD_ERR_INTERNAL.
///
/// # Safety
/// `patch` must point to a readable FdCreepPatch and `out` to a writable FdCreepCoefficients.
#[no_mangle]
pub unsafe extern "C" fn fd_creep_coefficients(
    patch: *const FdCreepPatch,
    scale: f64,
    out: *mut FdCreepCoefficients,
) -> c_int {
    guard(|| {
        non_null(patch, "patch")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null; the caller guarantees validity.
        let p = unsafe { *patch };
        let m = material(&p)?;
        let f = creep_coefficients(p.a, p.b, &m, scale).map_err(contact_failure)?;
        let r = FdCreepCoefficients {
            c11: f.kalker.c11,
            c22: f.kalker.c22,
            c23: f.kalker.c23,
            c33: f.kalker.c33,
            f11: f.f11,
            f22: f.f22,
            f23: f.f23,
            f33: f.f33,
        };
        // SAFETY: checked non-null above.
        unsafe { out.write(r) };
        Ok(())
    })
}

/// Kalker's dimensionless C11, C22, C23, C33 for a/b \[-\] and ν \[-\] (written to `out[0..4]`).
///
/// # Safety
/// `out` must point to 4 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn fd_kalker_coefficients(
    a_over_b: f64,
    poisson_ratio: f64,
    out: *mut f64,
) -> c_int {
    guard(|| {
        non_null(out, "out")?;
        let k = kalker_coefficients(a_over_b, poisson_ratio).map_err(contact_failure)?;
        // SAFETY: the caller guarantees 4 writable doubles.
        unsafe {
            out.write(k.c11);
            out.add(1).write(k.c22);
            out.add(2).write(k.c23);
            out.add(3).write(k.c33);
        }
        Ok(())
    })
}

/// FASTSIM for one patch, allocation-free (all state on the stack): forces on the wheel.
///
/// Returns FD_OK, FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT or FD_ERR_INTERNAL.
///
/// # Safety
/// `patch`, `options` must be readable, `out` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_fastsim(
    patch: *const FdCreepPatch,
    options: *const FdFastsimOptions,
    out: *mut FdCreepForces,
) -> c_int {
    guard(|| {
        non_null(patch, "patch")?;
        non_null(options, "options")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null; the caller guarantees validity.
        let (p, o) = unsafe { (*patch, *options) };
        let mut inp = FastsimInput::new(
            p.a,
            p.b,
            p.normal_force,
            p.friction,
            material(&p)?,
            creepage(&p),
        );
        inp.nx = o.nx as usize;
        inp.ny = o.ny as usize;
        inp.bound = if crate::flag("parabolic", o.parabolic, "0 elliptic, 1 parabolic bound")? {
            TractionBound::Parabolic
        } else {
            TractionBound::Elliptic
        };
        inp.flexibility = match o.flexibility {
            0 => Flexibility::Three,
            1 => Flexibility::Weighted,
            2 => Flexibility::Blended,
            v => {
                return Err(contact_failure(ContactError::InvalidInput {
                    name: "flexibility",
                    value: v as f64,
                    reason: "flexibility must be 0 (three), 1 (weighted) or 2 (blended)",
                }))
            }
        };
        inp.grid = if o.window == 0.0 {
            Grid::Strips
        } else {
            Grid::Rectangular { window: o.window }
        };
        inp.scale = o.scale;
        let t = fastsim_totals(&inp).map_err(contact_failure)?;
        // SAFETY: checked non-null above.
        unsafe {
            out.write(FdCreepForces {
                fx: t.fx,
                fy: t.fy,
                mz: t.mz,
                slip_area: t.slip_area,
            })
        };
        Ok(())
    })
}

/// Opaque work arrays of the exact solver (see [`fd_exact_workspace_new`]).
pub struct FdExactWorkspace {
    ws: ExactWorkspace,
}

/// Create an empty exact-solver workspace; it grows on its first solve and is then reused
/// without allocation by [`fd_exact_with_workspace`] for the same grid size. Not shareable
/// between concurrent calls: give each thread its own. On FD_OK `*out` owns the workspace:
/// free it with [`fd_exact_workspace_free`].
///
/// Returns FD_OK, FD_ERR_NULL_POINTER or FD_ERR_INTERNAL.
///
/// # Safety
/// `out` must point to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn fd_exact_workspace_new(out: *mut *mut FdExactWorkspace) -> c_int {
    guard(|| {
        non_null(out, "out")?;
        let ws = Box::new(FdExactWorkspace {
            ws: ExactWorkspace::new(),
        });
        // SAFETY: checked non-null above.
        unsafe { out.write(Box::into_raw(ws)) };
        Ok(())
    })
}

/// Free a workspace from [`fd_exact_workspace_new`]; NULL is ignored.
///
/// # Safety
/// `workspace` must be NULL or a pointer from [`fd_exact_workspace_new`], not in use by
/// another call, freed only once.
#[no_mangle]
pub unsafe extern "C" fn fd_exact_workspace_free(workspace: *mut FdExactWorkspace) {
    if !workspace.is_null() {
        // SAFETY: the pointer came from Box::into_raw in fd_exact_workspace_new.
        drop(unsafe { Box::from_raw(workspace) });
    }
}

fn exact_input(p: &FdCreepPatch, o: &FdExactOptions) -> Result<ExactInput, Failure> {
    let mut inp = ExactInput::new(
        p.a,
        p.b,
        p.normal_force,
        p.friction,
        material(p)?,
        creepage(p),
    );
    inp.nx = o.nx as usize;
    inp.ny = o.ny as usize;
    inp.window = if o.window == 0.0 {
        None
    } else {
        Some(o.window)
    };
    inp.pressure = if crate::flag(
        "hertz_pressure",
        o.hertz_pressure,
        "0 discrete normal problem, 1 Hertz pressure",
    )? {
        NormalPressure::Hertz
    } else {
        NormalPressure::Discrete
    };
    inp.tolerance = o.tolerance;
    inp.max_iterations = o.max_iterations as usize;
    Ok(inp)
}

/// Solve into `ws` and write the outputs.
///
/// # Safety
/// `patch`, `options` readable, `out` writable, `info` NULL or writable.
unsafe fn exact_into(
    ws: &mut ExactWorkspace,
    patch: *const FdCreepPatch,
    options: *const FdExactOptions,
    out: *mut FdCreepForces,
    info: *mut FdExactInfo,
) -> Result<(), Failure> {
    non_null(patch, "patch")?;
    non_null(options, "options")?;
    non_null(out, "out")?;
    // SAFETY: checked non-null; the caller guarantees validity.
    let (p, o) = unsafe { (*patch, *options) };
    let inp = exact_input(&p, &o)?;
    let r = exact_with(&inp, ws).map_err(contact_failure)?;
    // SAFETY: checked non-null above; `info` is checked here.
    unsafe {
        out.write(FdCreepForces {
            fx: r.fx,
            fy: r.fy,
            mz: r.mz,
            slip_area: r.slip_area,
        });
        if !info.is_null() {
            info.write(FdExactInfo {
                contact_area: r.contact_area,
                adhesion_area: r.adhesion_area,
                approach: r.approach,
                residual: r.residual,
                tangential_iterations: r.tangential_iterations as u32,
                normal_iterations: r.normal_iterations as u32,
            });
        }
    }
    Ok(())
}

/// Kalker's exact theory for one Hertzian patch: forces on the wheel and, if `info` is not
/// NULL, areas and iteration counts. Allocates a workspace per call; inside integrators use
/// [`fd_exact_with_workspace`].
///
/// Returns FD_OK, FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT, FD_ERR_CONVERGENCE (the message
/// has the residual) or FD_ERR_INTERNAL.
///
/// # Safety
/// `patch`, `options` readable, `out` writable, `info` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fd_exact(
    patch: *const FdCreepPatch,
    options: *const FdExactOptions,
    out: *mut FdCreepForces,
    info: *mut FdExactInfo,
) -> c_int {
    guard(|| {
        let mut ws = ExactWorkspace::new();
        // SAFETY: forwarded caller guarantees.
        unsafe { exact_into(&mut ws, patch, options, out, info) }
    })
}

/// As [`fd_exact`], in the caller's workspace: the same results bit for bit, and no heap
/// allocation once the workspace has solved a problem on the same grid size (nx, ny). Each
/// call re-initialises the workspace, so it may be reused after an error. Concurrent calls
/// must use separate workspaces.
///
/// Returns as [`fd_exact`].
///
/// # Safety
/// `workspace` must come from [`fd_exact_workspace_new`], not be freed and not be in use by
/// another call; `patch`, `options` readable, `out` writable, `info` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fd_exact_with_workspace(
    workspace: *mut FdExactWorkspace,
    patch: *const FdCreepPatch,
    options: *const FdExactOptions,
    out: *mut FdCreepForces,
    info: *mut FdExactInfo,
) -> c_int {
    guard(|| {
        non_null(workspace, "workspace")?;
        // SAFETY: checked non-null; the caller guarantees exclusive use.
        let ws = unsafe { &mut (*workspace).ws };
        // SAFETY: forwarded caller guarantees.
        unsafe { exact_into(ws, patch, options, out, info) }
    })
}

/// Build a creep table for Poisson's ratio `poisson_ratio` over the `n_ratios` increasing
/// ellipse ratios `ratios`, with `points` (odd) points per normalised-creepage axis over
/// ±range\[0..3\], each entry solved with FASTSIM (`exact_theory` = 0) or the exact theory (1; other
/// values are refused) on a
/// `grid` x `grid` grid. On FD_OK `*out` owns the table: free it with [`fd_creep_table_free`].
///
/// # Safety
/// `ratios` must point to `n_ratios` doubles, `range` to 3, `out` to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn fd_creep_table_new(
    poisson_ratio: f64,
    ratios: *const f64,
    n_ratios: usize,
    points: u32,
    range: *const f64,
    grid: u32,
    exact_theory: c_int,
    out: *mut *mut FdCreepTable,
) -> c_int {
    guard(|| {
        non_null(ratios, "ratios")?;
        non_null(range, "range")?;
        non_null(out, "out")?;
        if n_ratios == 0 || n_ratios > 1000 {
            return Err(contact_failure(ContactError::InvalidInput {
                name: "n_ratios",
                value: n_ratios as f64,
                reason: "the number of ellipse ratios must be 1..1000",
            }));
        }
        // SAFETY: the caller guarantees the lengths.
        let (rs, rg) = unsafe {
            (
                std::slice::from_raw_parts(ratios, n_ratios).to_vec(),
                std::slice::from_raw_parts(range, 3),
            )
        };
        let spec = TableSpec {
            theory: if crate::flag("exact_theory", exact_theory, "0 FASTSIM, 1 exact theory")? {
                TableTheory::Exact
            } else {
                TableTheory::Fastsim
            },
            poisson_ratio,
            ellipse_ratios: rs,
            points: points as usize,
            range: [rg[0], rg[1], rg[2]],
            grid: grid as usize,
        };
        let table = CreepTable::build(&spec).map_err(contact_failure)?;
        // SAFETY: checked non-null above.
        unsafe { out.write(Box::into_raw(Box::new(FdCreepTable { table }))) };
        Ok(())
    })
}

/// Forces on the wheel for one patch from a table (the patch's combined shear modulus is used;
/// the table's ν applies). Read-only: safe to call concurrently on one table.
///
/// # Safety
/// `table` must come from [`fd_creep_table_new`] and not be freed; `patch` readable, `out`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fd_creep_table_forces(
    table: *const FdCreepTable,
    patch: *const FdCreepPatch,
    out: *mut FdCreepForces,
) -> c_int {
    guard(|| {
        non_null(table, "table")?;
        non_null(patch, "patch")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null; the caller guarantees validity.
        let (t, p) = unsafe { (&*table, *patch) };
        let m = material(&p)?;
        let f = t
            .table
            .forces(
                p.a,
                p.b,
                p.normal_force,
                p.friction,
                m.shear_modulus,
                &creepage(&p),
            )
            .map_err(contact_failure)?;
        // SAFETY: checked non-null above.
        unsafe {
            out.write(FdCreepForces {
                fx: f.fx,
                fy: f.fy,
                mz: f.mz,
                slip_area: 0.0,
            })
        };
        Ok(())
    })
}

/// Free a table from [`fd_creep_table_new`]; NULL is ignored.
///
/// # Safety
/// `table` must be NULL or a pointer from [`fd_creep_table_new`], freed only once.
#[no_mangle]
pub unsafe extern "C" fn fd_creep_table_free(table: *mut FdCreepTable) {
    if !table.is_null() {
        // SAFETY: the pointer came from Box::into_raw in fd_creep_table_new.
        drop(unsafe { Box::from_raw(table) });
    }
}
