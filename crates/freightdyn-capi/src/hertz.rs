//! Hertz normal contact through the C ABI.

use crate::{contact_failure, guard, non_null};
use freightdyn_contact::{hertz, Curvatures, Elastic, HertzInput};
use std::ffi::c_int;

/// Inputs of [`fd_hertz`]. Curvatures are principal curvatures of each body at the contact point,
/// positive when convex, 0 when flat, negative when concave \[1/m\]; x is the rolling direction.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdHertzInput {
    /// Body 1 (wheel) curvature in its x–z plane \[1/m\].
    pub curvature_1x: f64,
    /// Body 1 curvature in its y–z plane \[1/m\].
    pub curvature_1y: f64,
    /// Body 2 (rail) curvature in its x–z plane \[1/m\].
    pub curvature_2x: f64,
    /// Body 2 curvature in its y–z plane \[1/m\].
    pub curvature_2y: f64,
    /// Angle between the bodies' x principal axes \[rad\].
    pub angle: f64,
    /// Young's modulus of body 1 \[Pa\].
    pub young_modulus_1: f64,
    /// Poisson's ratio of body 1 \[-\].
    pub poisson_ratio_1: f64,
    /// Young's modulus of body 2 \[Pa\].
    pub young_modulus_2: f64,
    /// Poisson's ratio of body 2 \[-\].
    pub poisson_ratio_2: f64,
    /// Normal load \[N\], > 0.
    pub normal_force: f64,
}

/// Outputs of [`fd_hertz`].
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct FdHertzResult {
    /// Semi-axis along the rolling direction (the relative principal axis nearest body 1's x) \[m\].
    pub a: f64,
    /// Semi-axis across it \[m\].
    pub b: f64,
    /// Angle from body 1's x axis to the a axis \[rad\].
    pub axis_angle: f64,
    /// Maximum pressure \[Pa\].
    pub max_pressure: f64,
    /// Mean pressure \[Pa\].
    pub mean_pressure: f64,
    /// Approach of distant points \[m\].
    pub approach: f64,
    /// a / b \[-\].
    pub ellipse_ratio: f64,
    /// Effective modulus E* \[Pa\].
    pub effective_modulus: f64,
}

/// Hertz normal contact: semi-axes, pressures and approach of the contact ellipse.
///
/// Returns FD_OK, FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT (NaN, load <= 0, bad elastic
/// constants, non-convex combined curvature) or FD_ERR_INTERNAL. `out` is written only on FD_OK.
///
/// # Safety
/// `input` must point to a readable `FdHertzInput` and `out` to a writable `FdHertzResult`
/// (either may be NULL, which is reported).
#[no_mangle]
pub unsafe extern "C" fn fd_hertz(input: *const FdHertzInput, out: *mut FdHertzResult) -> c_int {
    guard(|| {
        non_null(input, "input")?;
        non_null(out, "out")?;
        // SAFETY: checked non-null above; the caller guarantees validity.
        let i = unsafe { *input };
        let h = hertz(&HertzInput {
            body1: Curvatures {
                x: i.curvature_1x,
                y: i.curvature_1y,
            },
            body2: Curvatures {
                x: i.curvature_2x,
                y: i.curvature_2y,
            },
            angle: i.angle,
            material1: Elastic {
                young_modulus: i.young_modulus_1,
                poisson_ratio: i.poisson_ratio_1,
            },
            material2: Elastic {
                young_modulus: i.young_modulus_2,
                poisson_ratio: i.poisson_ratio_2,
            },
            normal_force: i.normal_force,
        })
        .map_err(contact_failure)?;
        let r = FdHertzResult {
            a: h.a,
            b: h.b,
            axis_angle: h.axis_angle,
            max_pressure: h.max_pressure,
            mean_pressure: h.mean_pressure,
            approach: h.approach,
            ellipse_ratio: h.ellipse_ratio,
            effective_modulus: h.effective_modulus,
        };
        // SAFETY: checked non-null above; the caller guarantees validity.
        unsafe { out.write(r) };
        Ok(())
    })
}
