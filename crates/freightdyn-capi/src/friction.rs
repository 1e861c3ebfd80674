//! Coulomb friction elements with memory through the C ABI, for a host integrator: the slider
//! (a stick/slip state machine with a holding-force break-away test) and the spring–slider
//! (Jenkins element: a spring in series with a massless slider). The same elements as
//! `freightdyn_core::elements::friction` and the Python `freightdyn.friction`.
//!
//! Sign conventions (`freightdyn_core::elements::friction`): x, v are the relative displacement
//! \[m\] and velocity \[m/s\] of side a with respect to side b; every force is on side a \[N\]; the
//! holding force h \[N\] is the force the element would have to exert on side a to keep the
//! relative acceleration zero (for a mass on ground with other forces Q, h = −Q).
//!
//! A handle holds the element's state (stick/slip state or slider position): one thread at a
//! time per handle; separate handles are independent.

use crate::{guard, non_null, Failure, FD_ERR_INVALID_INPUT};
use freightdyn_core::elements::friction::{BreakOut, Slider, SlipState, SpringSlider};
use freightdyn_core::CoreError;
use std::ffi::c_int;

/// Stuck: zero relative velocity, the element carries the holding force.
pub const FD_STICK: c_int = 0;
/// Sliding with positive relative velocity (friction force −F).
pub const FD_SLIP_POSITIVE: c_int = 1;
/// Sliding with negative relative velocity (friction force +F).
pub const FD_SLIP_NEGATIVE: c_int = -1;

/// Break-out force F(t, N) = (F₀ + μ·max(N, 0))·(1 + a·sin(ω_d·t + φ_d)) \[N\].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FdBreakOut {
    /// Constant part F₀ \[N\], ≥ 0.
    pub force: f64,
    /// Load coefficient μ \[-\], ≥ 0 (0 for a constant force).
    pub load_coefficient: f64,
    /// Relative dither amplitude a \[-\], 0 ≤ a < 1 (0 for none).
    pub dither_amplitude: f64,
    /// Dither angular frequency ω_d \[rad/s\], ≥ 0.
    pub dither_angular_frequency: f64,
    /// Dither phase φ_d \[rad\].
    pub dither_phase: f64,
}

/// A slider (opaque; [`fd_slider_new`], [`fd_slider_free`]).
pub struct FdSlider {
    slider: Slider,
}

/// A spring–slider (opaque; [`fd_spring_slider_new`], [`fd_spring_slider_free`]).
pub struct FdSpringSlider {
    element: SpringSlider,
}

fn core_failure(e: CoreError) -> Failure {
    Failure::from((e.kind(), e))
}

/// # Safety
/// `b` must be NULL (reported) or readable.
unsafe fn breakout(b: *const FdBreakOut) -> Result<BreakOut, Failure> {
    non_null(b, "breakout")?;
    // SAFETY: checked non-null; readable per the contract.
    let b = unsafe { *b };
    let mut out = BreakOut::constant(b.force).map_err(core_failure)?;
    if b.load_coefficient != 0.0 || !b.load_coefficient.is_finite() {
        out = out
            .with_load_coefficient(b.load_coefficient)
            .map_err(core_failure)?;
    }
    if b.dither_amplitude != 0.0
        || b.dither_angular_frequency != 0.0
        || b.dither_phase != 0.0
        || !(b.dither_amplitude.is_finite()
            && b.dither_angular_frequency.is_finite()
            && b.dither_phase.is_finite())
    {
        out = out
            .with_dither(
                b.dither_amplitude,
                b.dither_angular_frequency,
                b.dither_phase,
            )
            .map_err(core_failure)?;
    }
    Ok(out)
}

fn state_of(value: c_int) -> Result<SlipState, Failure> {
    match value {
        FD_STICK => Ok(SlipState::Stick),
        FD_SLIP_POSITIVE => Ok(SlipState::SlipPositive),
        FD_SLIP_NEGATIVE => Ok(SlipState::SlipNegative),
        v => Err(Failure(
            FD_ERR_INVALID_INPUT,
            format!(
                "invalid input: state = {v}: must be FD_STICK (0), FD_SLIP_POSITIVE (1) or \
                 FD_SLIP_NEGATIVE (-1)"
            ),
        )),
    }
}

fn code_of(state: SlipState) -> c_int {
    match state {
        SlipState::Stick => FD_STICK,
        SlipState::SlipPositive => FD_SLIP_POSITIVE,
        SlipState::SlipNegative => FD_SLIP_NEGATIVE,
    }
}

/// Every argument finite, or FD_ERR_INVALID_INPUT naming the first that is not.
fn finite(values: &[(&str, f64, &str)]) -> Result<(), Failure> {
    for (name, v, unit) in values {
        if !v.is_finite() {
            return Err(Failure(
                FD_ERR_INVALID_INPUT,
                format!("invalid input: {name} = {v} {unit}: must be finite"),
            ));
        }
    }
    Ok(())
}

/// # Safety
/// `p` must be NULL (reported) or a live handle.
unsafe fn live<'a, T>(p: *const T, name: &str) -> Result<&'a T, Failure> {
    non_null(p, name)?;
    // SAFETY: a live handle per the contract.
    Ok(unsafe { &*p })
}

/// # Safety
/// `p` must be NULL (reported) or a live handle used by this thread only.
unsafe fn live_mut<'a, T>(p: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    non_null(p, name)?;
    // SAFETY: a live handle, exclusive per the contract.
    Ok(unsafe { &mut *p })
}

/// # Safety
/// `out` must be NULL (reported) or writable.
unsafe fn put<T>(out: *mut T, name: &str, value: T) -> Result<(), Failure> {
    non_null(out, name)?;
    // SAFETY: checked non-null; writable per the contract.
    unsafe { out.write(value) };
    Ok(())
}

/// Create a slider with break-out force `breakout` in state `state` (FD_STICK,
/// FD_SLIP_POSITIVE or FD_SLIP_NEGATIVE).
///
/// Returns FD_OK (and `*out` = a new handle), FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT (a
/// negative or NaN force, a dither amplitude ≥ 1, an unknown state) or FD_ERR_INTERNAL.
///
/// # Safety
/// `breakout` readable, `out` writable (either may be NULL, which is reported).
#[no_mangle]
pub unsafe extern "C" fn fd_slider_new(
    breakout: *const FdBreakOut,
    state: c_int,
    out: *mut *mut FdSlider,
) -> c_int {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: per the contract.
        let b = unsafe { self::breakout(breakout) }?;
        let slider = Slider::new(b, state_of(state)?);
        // SAFETY: checked non-null.
        unsafe { out.write(Box::into_raw(Box::new(FdSlider { slider }))) };
        Ok(())
    })
}

/// Free a slider (NULL is ignored).
///
/// # Safety
/// `slider` must be NULL or a handle from [`fd_slider_new`] not freed before.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_free(slider: *mut FdSlider) {
    if !slider.is_null() {
        // SAFETY: created by Box::into_raw in fd_slider_new.
        drop(unsafe { Box::from_raw(slider) });
    }
}

/// The slider's friction force on side a \[N\] in its current state: the holding force `hold`
/// \[N\] when stuck, ∓F when slipping in the ± direction, at time `time` \[s\] and normal load
/// `normal_load` \[N\] (compressive positive).
///
/// Returns FD_OK, FD_ERR_NULL_POINTER or FD_ERR_INVALID_INPUT (a NaN or infinite argument).
///
/// # Safety
/// `slider` a live handle, `force` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_force(
    slider: *const FdSlider,
    hold: f64,
    time: f64,
    normal_load: f64,
    force: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let s = unsafe { live(slider, "slider") }?;
        finite(&[
            ("hold", hold, "N"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        // SAFETY: per the contract.
        unsafe { put(force, "force", s.slider.force(hold, time, normal_load)) }
    })
}

/// The event function of the current state: F − |h| when stuck \[N\], ±v when slipping in the ±
/// direction \[m/s\]; it crosses zero where the state switches (for hosts that locate events).
///
/// Returns as [`fd_slider_force`].
///
/// # Safety
/// `slider` a live handle, `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_event_value(
    slider: *const FdSlider,
    velocity: f64,
    hold: f64,
    time: f64,
    normal_load: f64,
    value: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let s = unsafe { live(slider, "slider") }?;
        finite(&[
            ("velocity", velocity, "m/s"),
            ("hold", hold, "N"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        // SAFETY: per the contract.
        unsafe {
            put(
                value,
                "value",
                s.slider.event_value(velocity, hold, time, normal_load),
            )
        }
    })
}

/// Switch at an event located at `time` \[s\]: a slip that reached zero velocity sticks if
/// |h| ≤ F and otherwise reverses; a stick breaks away against `hold` \[N\] (evaluated with zero
/// relative velocity). Writes the new state to `*state`; the host sets the relative velocity to
/// zero.
///
/// Returns as [`fd_slider_force`].
///
/// # Safety
/// `slider` a live handle used by this thread only, `state` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_switch(
    slider: *mut FdSlider,
    hold: f64,
    time: f64,
    normal_load: f64,
    state: *mut c_int,
) -> c_int {
    guard(|| {
        non_null(state, "state")?;
        // SAFETY: per the contract.
        let s = unsafe { live_mut(slider, "slider") }?;
        finite(&[
            ("hold", hold, "N"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        let new = s.slider.switch(hold, time, normal_load);
        // SAFETY: per the contract.
        unsafe { put(state, "state", code_of(new)) }
    })
}

/// State update by inspection after a host step without event location: a slip whose velocity
/// `velocity` \[m/s\] changed sign, or a stick whose holding force `hold` \[N\] exceeds F, switches as
/// in [`fd_slider_switch`]. Writes 1 to `*changed` when the state changed (then, if the new state
/// is FD_STICK, the host sets the relative velocity to zero), else 0.
///
/// Returns as [`fd_slider_force`].
///
/// # Safety
/// `slider` a live handle used by this thread only, `changed` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_update(
    slider: *mut FdSlider,
    velocity: f64,
    hold: f64,
    time: f64,
    normal_load: f64,
    changed: *mut c_int,
) -> c_int {
    guard(|| {
        non_null(changed, "changed")?;
        // SAFETY: per the contract.
        let s = unsafe { live_mut(slider, "slider") }?;
        finite(&[
            ("velocity", velocity, "m/s"),
            ("hold", hold, "N"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        let c = s.slider.update(velocity, hold, time, normal_load);
        // SAFETY: per the contract.
        unsafe { put(changed, "changed", c_int::from(c)) }
    })
}

/// The slider's current state (FD_STICK, FD_SLIP_POSITIVE, FD_SLIP_NEGATIVE) to `*state`.
///
/// Returns FD_OK or FD_ERR_NULL_POINTER.
///
/// # Safety
/// `slider` a live handle, `state` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_state(slider: *const FdSlider, state: *mut c_int) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let s = unsafe { live(slider, "slider") }?;
        // SAFETY: per the contract.
        unsafe { put(state, "state", code_of(s.slider.state())) }
    })
}

/// Set the slider's state (initial conditions).
///
/// Returns FD_OK, FD_ERR_NULL_POINTER or FD_ERR_INVALID_INPUT (an unknown state).
///
/// # Safety
/// `slider` a live handle used by this thread only.
#[no_mangle]
pub unsafe extern "C" fn fd_slider_set_state(slider: *mut FdSlider, state: c_int) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let s = unsafe { live_mut(slider, "slider") }?;
        s.slider.set_state(state_of(state)?);
        Ok(())
    })
}

/// Create a spring–slider: series stiffness `stiffness` \[N/m\] (> 0), break-out force
/// `breakout`, slider position `slider_position` z \[m\] (the relative displacement at which the
/// spring is relaxed).
///
/// Returns FD_OK (and `*out`), FD_ERR_NULL_POINTER, FD_ERR_INVALID_INPUT or FD_ERR_INTERNAL.
///
/// # Safety
/// `breakout` readable, `out` writable (either may be NULL, which is reported).
#[no_mangle]
pub unsafe extern "C" fn fd_spring_slider_new(
    stiffness: f64,
    breakout: *const FdBreakOut,
    slider_position: f64,
    out: *mut *mut FdSpringSlider,
) -> c_int {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: per the contract.
        let b = unsafe { self::breakout(breakout) }?;
        let element = SpringSlider::new(stiffness, b, slider_position).map_err(core_failure)?;
        // SAFETY: checked non-null.
        unsafe { out.write(Box::into_raw(Box::new(FdSpringSlider { element }))) };
        Ok(())
    })
}

/// Free a spring–slider (NULL is ignored).
///
/// # Safety
/// `element` must be NULL or a handle from [`fd_spring_slider_new`] not freed before.
#[no_mangle]
pub unsafe extern "C" fn fd_spring_slider_free(element: *mut FdSpringSlider) {
    if !element.is_null() {
        // SAFETY: created by Box::into_raw in fd_spring_slider_new.
        drop(unsafe { Box::from_raw(element) });
    }
}

/// Force on side a \[N\] at relative displacement `displacement` \[m\], time `time` \[s\] and normal
/// load `normal_load` \[N\]: −k_s·(x − z) capped at ±F, with the slider where it was last
/// committed.
///
/// Returns FD_OK, FD_ERR_NULL_POINTER or FD_ERR_INVALID_INPUT (a NaN or infinite argument).
///
/// # Safety
/// `element` a live handle, `force` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_spring_slider_force(
    element: *const FdSpringSlider,
    displacement: f64,
    time: f64,
    normal_load: f64,
    force: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let e = unsafe { live(element, "element") }?;
        finite(&[
            ("displacement", displacement, "m"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        // SAFETY: per the contract.
        unsafe {
            put(
                force,
                "force",
                e.element.force(displacement, time, normal_load),
            )
        }
    })
}

/// The state at `displacement` \[m\]: FD_STICK below the cap, else the slip direction.
///
/// Returns as [`fd_spring_slider_force`].
///
/// # Safety
/// `element` a live handle, `state` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_spring_slider_state(
    element: *const FdSpringSlider,
    displacement: f64,
    time: f64,
    normal_load: f64,
    state: *mut c_int,
) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let e = unsafe { live(element, "element") }?;
        finite(&[
            ("displacement", displacement, "m"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        let s = e.element.state(displacement, time, normal_load);
        // SAFETY: per the contract.
        unsafe { put(state, "state", code_of(s)) }
    })
}

/// Commit a host step: move the slider so that the spring force at `displacement` \[m\] does not
/// exceed F; writes the slider travel |Δz| \[m\] to `*travel` (the step dissipates F·|Δz|).
///
/// Returns as [`fd_spring_slider_force`].
///
/// # Safety
/// `element` a live handle used by this thread only, `travel` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_spring_slider_commit(
    element: *mut FdSpringSlider,
    displacement: f64,
    time: f64,
    normal_load: f64,
    travel: *mut f64,
) -> c_int {
    guard(|| {
        non_null(travel, "travel")?;
        // SAFETY: per the contract.
        let e = unsafe { live_mut(element, "element") }?;
        finite(&[
            ("displacement", displacement, "m"),
            ("time", time, "s"),
            ("normal_load", normal_load, "N"),
        ])?;
        let t = e.element.commit(displacement, time, normal_load);
        // SAFETY: per the contract.
        unsafe { put(travel, "travel", t) }
    })
}

/// The slider position z \[m\] to `*position`.
///
/// Returns FD_OK or FD_ERR_NULL_POINTER.
///
/// # Safety
/// `element` a live handle, `position` writable.
#[no_mangle]
pub unsafe extern "C" fn fd_spring_slider_position(
    element: *const FdSpringSlider,
    position: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: per the contract.
        let e = unsafe { live(element, "element") }?;
        // SAFETY: per the contract.
        unsafe { put(position, "position", e.element.slider_position()) }
    })
}
