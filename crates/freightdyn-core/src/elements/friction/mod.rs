//! Coulomb friction elements for time-domain simulation, and their quasi-linear equivalents.
//!
//! Freight-car suspension damping is dry friction (friction wedges, centerplates, side bearers).
//! Coulomb's law, f = −F·sgn(v), is undefined at zero relative velocity v: a body at rest stays
//! at rest while the force needed to hold it is below the break-out force F. The FRA
//! freight-car project (Law & Cooperrider, *Freight Car Dynamics, Final Report*, 1981, ch. 2,
//! "Coulomb Friction", and its report *Analog and Digital Computer Simulation of Coulomb
//! Friction*, 1977) compared three ways of simulating it; this module provides them and a fourth,
//! the slider with a spring in series:
//!
//! * [`Comparator`]: the analog comparator and electronic switch. Outside a switching band
//!   |v| > v_s the comparator outputs −F·sgn(v) (an ideal relay); inside it the switch makes the
//!   element carry the holding force h (so the relative acceleration is zero) while |h| ≤ F, and
//!   saturates at F·sgn(h) otherwise. It has no memory; with v_s = 0 it is the bare relay, which a
//!   fixed-step digital integrator turns into chatter of size F·Δt/m around v = 0.
//! * [`ViscousBand`]: the linear viscous band, f = −F·v/v_b for |v| ≤ v_b and −F·sgn(v)
//!   outside. Continuous, memoryless, but stiff: its damping F/v_b limits an explicit step, and a
//!   stuck body creeps at a speed below v_b.
//! * [`Slider`]: a stick/slip state machine. In [`SlipState::Stick`] the relative velocity is held
//!   at zero and the element carries the holding force; it breaks away when |h| exceeds the
//!   break-out force, and sticks again when a slip reaches zero relative velocity with |h| ≤ F.
//!   The report found this the most accurate model for digital simulation.
//! * [`SpringSlider`]: a spring of stiffness k_s in series with a massless slider (a friction
//!   wedge or a centerplate with compliance; Jenkins' element). Its memory is the slider position
//!   z: the force is −k_s·(x − z) with |k_s·(x − z)| ≤ F, and z moves only when the spring force
//!   reaches F. It needs no holding force and no event location.
//!
//! The break-out force ([`BreakOut`]) may vary with time (dither, as the report's hybrid
//! simulations added, ch. 3 "Suspension Dither") and with the normal load:
//! F(t, N) = (F₀ + μ·max(N, 0))·(1 + a·sin(ω_d·t + φ_d)).
//!
//! Sign conventions: x and v are the relative displacement \[m\] and velocity \[m/s\] of side *a*
//! of the element with respect to side *b*; every force returned here acts on side *a* (side *b*
//! gets the opposite). The **holding force** h \[N\] is the force the element would have to exert on
//! side *a* to keep the relative acceleration zero, given every other force on the system; for a
//! mass on ground with other forces Q, h = −Q. The caller computes h (see
//! `testsystems::oscillator` for a one-degree-of-freedom example).
//!
//! **In a multi-body model** the holding force of a slider between bodies a and b is the
//! constraint force that makes their relative acceleration zero. With mass matrix M, the other
//! generalised forces Q and the element's direction vector J (relative velocity w = Jᵀ·q̇), the
//! relative acceleration with element force f is Jᵀ·M⁻¹·(Q + J·f), so
//! h = −(Jᵀ·M⁻¹·J)⁻¹·Jᵀ·M⁻¹·Q; with several stuck sliders, h solves the small linear system of
//! their rows (and a slider whose h exceeds F breaks away, after which the others' h change).
//! Applying f = h in every stage keeps w at zero exactly in RK4 (w is linear in the state and its
//! derivative is zero at every stage); the one-degree-of-freedom test system instead zeroes the
//! mass's derivatives while stuck, which is the same thing there. The element's normal load N may
//! be any model quantity (a wedge's load follows the bolster spring force); it is read at each
//! evaluation.
//!
//! Equivalent (describing-function and statistical) linearisations of these elements are in
//! [`describing`].

pub mod describing;
pub mod hysteretic;

use crate::error::{CoreError, Result};

fn check_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must be finite",
        })
    }
}

fn check_non_negative(name: &'static str, value: f64) -> Result<f64> {
    check_finite(name, value)?;
    if value < 0.0 {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must not be negative",
        });
    }
    Ok(value)
}

fn check_positive(name: &'static str, value: f64) -> Result<f64> {
    check_finite(name, value)?;
    if value <= 0.0 {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must be positive",
        });
    }
    Ok(value)
}

/// Break-out (and sliding) force of a friction surface, varying with time and normal load.
///
/// F(t, N) = (F₀ + μ·max(N, 0))·(1 + a·sin(ω_d·t + φ_d)) \[N\]. A tensile load (N < 0, the
/// surfaces separating) adds nothing. Construct with [`BreakOut::constant`] and the `with_*`
/// builders, which validate their arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BreakOut {
    force: f64,
    load_coefficient: f64,
    dither_amplitude: f64,
    dither_angular_frequency: f64,
    dither_phase: f64,
}

impl BreakOut {
    /// A constant break-out force F₀ ≥ 0 \[N\] (a friction wedge: a few kN to tens of kN).
    pub fn constant(force: f64) -> Result<Self> {
        Ok(Self {
            force: check_non_negative("breakout_force", force)?,
            load_coefficient: 0.0,
            dither_amplitude: 0.0,
            dither_angular_frequency: 0.0,
            dither_phase: 0.0,
        })
    }

    /// A constant force known to be valid (finite, ≥ 0) at compile time, for defaults.
    pub(crate) const fn known_valid(force: f64) -> Self {
        Self {
            force,
            load_coefficient: 0.0,
            dither_amplitude: 0.0,
            dither_angular_frequency: 0.0,
            dither_phase: 0.0,
        }
    }

    /// Add a load-proportional part μ·max(N, 0), μ ≥ 0 \[-\] (a friction coefficient, 0.2–0.5 for
    /// dry steel on steel).
    pub fn with_load_coefficient(mut self, coefficient: f64) -> Result<Self> {
        self.load_coefficient = check_non_negative("load_coefficient", coefficient)?;
        Ok(self)
    }

    /// Add dither: a relative variation a·sin(ω_d·t + φ_d) with 0 ≤ a < 1 \[-\], ω_d ≥ 0 \[rad/s\],
    /// φ_d \[rad\].
    pub fn with_dither(
        mut self,
        amplitude: f64,
        angular_frequency: f64,
        phase: f64,
    ) -> Result<Self> {
        let a = check_non_negative("dither_amplitude", amplitude)?;
        if a >= 1.0 {
            return Err(CoreError::InvalidInput {
                name: "dither_amplitude",
                value: a,
                reason: "must be below 1 (the break-out force must stay positive)",
            });
        }
        self.dither_amplitude = a;
        self.dither_angular_frequency =
            check_non_negative("dither_angular_frequency", angular_frequency)?;
        self.dither_phase = check_finite("dither_phase", phase)?;
        Ok(self)
    }

    /// The constant part F₀ \[N\].
    pub fn base_force(&self) -> f64 {
        self.force
    }

    /// Whether the force is the same at every time and load (no dither, no load part).
    pub fn is_constant(&self) -> bool {
        self.dither_amplitude == 0.0 && self.load_coefficient == 0.0
    }

    /// The largest value the force takes at normal load `normal_load` \[N\] over all times \[N\].
    pub fn peak(&self, normal_load: f64) -> f64 {
        (self.force + self.load_coefficient * normal_load.max(0.0)) * (1.0 + self.dither_amplitude)
    }

    /// The break-out force at time `time` \[s\] and normal load `normal_load` \[N\] (compressive
    /// positive) \[N\].
    #[inline]
    pub fn at(&self, time: f64, normal_load: f64) -> f64 {
        let base = self.force + self.load_coefficient * normal_load.max(0.0);
        if self.dither_amplitude == 0.0 {
            base
        } else {
            base * (1.0
                + self.dither_amplitude
                    * (self.dither_angular_frequency * time + self.dither_phase).sin())
        }
    }
}

/// Stick/slip state of a friction element with memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SlipState {
    /// The surfaces are stuck: zero relative velocity, the element carries the holding force.
    Stick,
    /// Sliding with positive relative velocity; the friction force is −F.
    SlipPositive,
    /// Sliding with negative relative velocity; the friction force is +F.
    SlipNegative,
}

impl SlipState {
    /// +1 for [`SlipState::SlipPositive`], −1 for [`SlipState::SlipNegative`], 0 when stuck.
    pub fn direction(self) -> f64 {
        match self {
            SlipState::Stick => 0.0,
            SlipState::SlipPositive => 1.0,
            SlipState::SlipNegative => -1.0,
        }
    }

    /// The slip state that the holding force `hold` \[N\] drives: motion opposes the holding force.
    fn driven_by(hold: f64) -> SlipState {
        if hold > 0.0 {
            SlipState::SlipNegative
        } else {
            SlipState::SlipPositive
        }
    }
}

/// Comparator and electronic switch: an ideal relay with a stick logic inside a velocity band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparator {
    breakout: BreakOut,
    switch_velocity: f64,
}

impl Comparator {
    /// A comparator with break-out force `breakout` and switching band |v| ≤ `switch_velocity`
    /// (v_s ≥ 0 \[m/s\]; 0 gives the bare relay).
    pub fn new(breakout: BreakOut, switch_velocity: f64) -> Result<Self> {
        Ok(Self {
            breakout,
            switch_velocity: check_non_negative("switch_velocity", switch_velocity)?,
        })
    }

    /// The break-out force law.
    pub fn breakout(&self) -> &BreakOut {
        &self.breakout
    }

    /// The switching band v_s \[m/s\].
    pub fn switch_velocity(&self) -> f64 {
        self.switch_velocity
    }

    /// Friction force on side *a* \[N\] at relative velocity `velocity` \[m/s\], holding force
    /// `hold` \[N\], time `time` \[s\] and normal load `normal_load` \[N\].
    #[inline]
    pub fn force(&self, velocity: f64, hold: f64, time: f64, normal_load: f64) -> f64 {
        let f = self.breakout.at(time, normal_load);
        if velocity.abs() > self.switch_velocity {
            -f * velocity.signum()
        } else if hold.abs() <= f {
            hold
        } else {
            f * hold.signum()
        }
    }

    /// Whether the switch is closed (the element holds) at these arguments.
    pub fn is_holding(&self, velocity: f64, hold: f64, time: f64, normal_load: f64) -> bool {
        velocity.abs() <= self.switch_velocity && hold.abs() <= self.breakout.at(time, normal_load)
    }
}

/// Linear viscous band: viscous below the band velocity, Coulomb outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscousBand {
    breakout: BreakOut,
    band_velocity: f64,
}

impl ViscousBand {
    /// A viscous band of half-width `band_velocity` (v_b > 0 \[m/s\]).
    pub fn new(breakout: BreakOut, band_velocity: f64) -> Result<Self> {
        Ok(Self {
            breakout,
            band_velocity: check_positive("band_velocity", band_velocity)?,
        })
    }

    /// The break-out force law.
    pub fn breakout(&self) -> &BreakOut {
        &self.breakout
    }

    /// The band half-width v_b \[m/s\].
    pub fn band_velocity(&self) -> f64 {
        self.band_velocity
    }

    /// The largest damping coefficient of the band, F_peak/v_b, at normal load `normal_load` \[N\]
    /// \[N·s/m\]; it sets the stability limit of explicit integrators.
    pub fn peak_damping(&self, normal_load: f64) -> f64 {
        self.breakout.peak(normal_load) / self.band_velocity
    }

    /// Friction force on side *a* \[N\] at relative velocity `velocity` \[m/s\].
    #[inline]
    pub fn force(&self, velocity: f64, time: f64, normal_load: f64) -> f64 {
        -self.breakout.at(time, normal_load) * (velocity / self.band_velocity).clamp(-1.0, 1.0)
    }
}

/// Slider: a stick/slip state machine with a holding-force break-away test.
///
/// The integrator (or model) keeps the relative velocity at zero while the slider is stuck, and
/// either locates the events (see [`Slider::event_value`]) or inspects the state after each step
/// ([`Slider::update`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slider {
    breakout: BreakOut,
    state: SlipState,
}

impl Slider {
    /// A slider in state `state`.
    pub fn new(breakout: BreakOut, state: SlipState) -> Self {
        Self { breakout, state }
    }

    /// The break-out force law.
    pub fn breakout(&self) -> &BreakOut {
        &self.breakout
    }

    /// The current stick/slip state.
    pub fn state(&self) -> SlipState {
        self.state
    }

    /// Set the stick/slip state (initial conditions).
    pub fn set_state(&mut self, state: SlipState) {
        self.state = state;
    }

    /// Friction force on side *a* \[N\] in the current state: the holding force `hold` \[N\] when
    /// stuck, ∓F when slipping in ± direction.
    #[inline]
    pub fn force(&self, hold: f64, time: f64, normal_load: f64) -> f64 {
        match self.state {
            SlipState::Stick => hold,
            SlipState::SlipPositive => -self.breakout.at(time, normal_load),
            SlipState::SlipNegative => self.breakout.at(time, normal_load),
        }
    }

    /// A value that stays non-negative while the current state persists and crosses zero at the
    /// switching event: F − |h| when stuck \[N\], ±v when slipping in ± direction \[m/s\].
    #[inline]
    pub fn event_value(&self, velocity: f64, hold: f64, time: f64, normal_load: f64) -> f64 {
        match self.state {
            SlipState::Stick => self.breakout.at(time, normal_load) - hold.abs(),
            SlipState::SlipPositive => velocity,
            SlipState::SlipNegative => -velocity,
        }
    }

    /// Switch at an event located at time `time` \[s\]: a slip that reached zero relative velocity
    /// sticks if |h| ≤ F and otherwise reverses (non-stop motion); a stick breaks away against
    /// the holding force (its event is |h| reaching F, so it breaks away even when a located
    /// crossing leaves |h| a round-off below F). `hold` \[N\] is evaluated with zero relative
    /// velocity. Returns the new state; the caller sets the relative velocity to zero.
    pub fn switch(&mut self, hold: f64, time: f64, normal_load: f64) -> SlipState {
        let f = self.breakout.at(time, normal_load);
        self.state = if self.state != SlipState::Stick && hold.abs() <= f {
            SlipState::Stick
        } else {
            SlipState::driven_by(hold)
        };
        self.state
    }

    /// State update by inspection after a step of an integrator without event location: a slip
    /// whose velocity changed sign, or a stick whose holding force exceeds the break-out force,
    /// switches as in [`Slider::switch`]. `hold` \[N\] must be evaluated with zero relative velocity.
    /// Returns `true` if the state changed (the caller then sets the relative velocity to zero
    /// when the new state is a stick; a reversed slip keeps its velocity).
    #[inline]
    pub fn update(&mut self, velocity: f64, hold: f64, time: f64, normal_load: f64) -> bool {
        if self.event_value(velocity, hold, time, normal_load) >= 0.0 {
            return false;
        }
        let before = self.state;
        self.switch(hold, time, normal_load);
        self.state != before
    }
}

/// Spring in series with a slider (Jenkins element): a friction wedge or centerplate with
/// compliance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringSlider {
    stiffness: f64,
    breakout: BreakOut,
    slider_position: f64,
}

impl SpringSlider {
    /// A spring of stiffness `stiffness` (k_s > 0 \[N/m\]) in series with a slider of break-out
    /// force `breakout`, with the slider at `slider_position` z \[m\] (relative displacement at which
    /// the spring is relaxed).
    pub fn new(stiffness: f64, breakout: BreakOut, slider_position: f64) -> Result<Self> {
        Ok(Self {
            stiffness: check_positive("series_stiffness", stiffness)?,
            breakout,
            slider_position: check_finite("slider_position", slider_position)?,
        })
    }

    /// The series stiffness k_s \[N/m\].
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// The break-out force law.
    pub fn breakout(&self) -> &BreakOut {
        &self.breakout
    }

    /// The slider position z \[m\].
    pub fn slider_position(&self) -> f64 {
        self.slider_position
    }

    /// Force on side *a* \[N\] at relative displacement `displacement` \[m\], with the slider where it
    /// was last committed and the spring force capped at F (the value the element takes if the
    /// slider moves during the step).
    #[inline]
    pub fn force(&self, displacement: f64, time: f64, normal_load: f64) -> f64 {
        let cap = self.breakout.at(time, normal_load);
        (-self.stiffness * (displacement - self.slider_position)).clamp(-cap, cap)
    }

    /// The state at relative displacement `displacement` \[m\]: stuck below the cap, slipping in the
    /// direction of the deflection at it.
    pub fn state(&self, displacement: f64, time: f64, normal_load: f64) -> SlipState {
        let cap = self.breakout.at(time, normal_load);
        let spring = self.stiffness * (displacement - self.slider_position);
        if spring.abs() < cap {
            SlipState::Stick
        } else if spring > 0.0 {
            SlipState::SlipPositive
        } else {
            SlipState::SlipNegative
        }
    }

    /// Move the slider so that the spring force at `displacement` \[m\] does not exceed F; returns
    /// the slider travel |Δz| \[m\] (the dissipated energy of the step is F·|Δz|).
    pub fn commit(&mut self, displacement: f64, time: f64, normal_load: f64) -> f64 {
        let reach = self.breakout.at(time, normal_load) / self.stiffness;
        let z = self
            .slider_position
            .clamp(displacement - reach, displacement + reach);
        let travel = (z - self.slider_position).abs();
        self.slider_position = z;
        travel
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are intended where the law is piecewise constant
mod tests {
    use super::*;

    #[test]
    fn breakout_varies_with_load_and_time() {
        let b = BreakOut::constant(100.0)
            .and_then(|b| b.with_load_coefficient(0.25))
            .and_then(|b| b.with_dither(0.1, 2.0, 0.0))
            .expect("valid");
        // t = π/4: sin(2t) = 1.
        let t = std::f64::consts::FRAC_PI_4;
        assert!((b.at(t, 400.0) - (100.0 + 100.0) * 1.1).abs() < 1e-12);
        assert!(
            (b.at(0.0, -50.0) - 100.0).abs() < 1e-12,
            "tension adds nothing"
        );
        assert!((b.peak(400.0) - 220.0).abs() < 1e-12);
        assert!(!b.is_constant());
    }

    #[test]
    fn breakout_rejects_bad_input() {
        assert!(BreakOut::constant(-1.0).is_err());
        assert!(BreakOut::constant(f64::NAN).is_err());
        let b = BreakOut::constant(1.0).expect("valid");
        assert!(b.with_load_coefficient(-0.1).is_err());
        assert!(b.with_dither(1.0, 1.0, 0.0).is_err());
        assert!(b.with_dither(0.5, f64::INFINITY, 0.0).is_err());
        assert!(ViscousBand::new(b, 0.0).is_err());
        assert!(Comparator::new(b, -1.0).is_err());
        assert!(SpringSlider::new(0.0, b, 0.0).is_err());
    }

    #[test]
    fn comparator_relay_and_switch() {
        let c = Comparator::new(BreakOut::constant(10.0).expect("valid"), 0.01).expect("valid");
        assert_eq!(c.force(1.0, 3.0, 0.0, 0.0), -10.0);
        assert_eq!(c.force(-1.0, 3.0, 0.0, 0.0), 10.0);
        assert_eq!(c.force(0.001, 3.0, 0.0, 0.0), 3.0, "holds inside the band");
        assert_eq!(c.force(0.001, -30.0, 0.0, 0.0), -10.0, "saturates");
        assert!(c.is_holding(0.0, 9.9, 0.0, 0.0));
    }

    #[test]
    fn viscous_band_is_continuous_and_saturates() {
        let v = ViscousBand::new(BreakOut::constant(10.0).expect("valid"), 0.1).expect("valid");
        assert!((v.force(0.05, 0.0, 0.0) + 5.0).abs() < 1e-12);
        assert_eq!(v.force(2.0, 0.0, 0.0), -10.0);
        assert_eq!(v.force(-2.0, 0.0, 0.0), 10.0);
        assert!((v.peak_damping(0.0) - 100.0).abs() < 1e-12);
    }

    #[test]
    fn slider_sticks_reverses_and_breaks_away() {
        let mut s = Slider::new(
            BreakOut::constant(10.0).expect("valid"),
            SlipState::SlipPositive,
        );
        assert_eq!(s.force(0.0, 0.0, 0.0), -10.0);
        assert!(s.event_value(0.5, 0.0, 0.0, 0.0) > 0.0);
        // Velocity reached zero with a small holding force: stick.
        assert!(s.update(-1e-6, 4.0, 0.0, 0.0));
        assert_eq!(s.state(), SlipState::Stick);
        assert_eq!(s.force(4.0, 0.0, 0.0), 4.0);
        // The holding force grows beyond break-out: slip against it.
        assert!(!s.update(0.0, 9.0, 0.0, 0.0));
        assert!(s.update(0.0, 11.0, 0.0, 0.0));
        assert_eq!(s.state(), SlipState::SlipNegative);
        // Velocity reaches zero while the forces push on: reverse without stopping.
        assert_eq!(s.switch(-12.0, 0.0, 0.0), SlipState::SlipPositive);
        // A located break-away switches a stuck slider even if |h| ended a hair below F.
        s.set_state(SlipState::Stick);
        assert_eq!(s.switch(10.0 - 1e-14, 0.0, 0.0), SlipState::SlipNegative);
    }

    #[test]
    fn spring_slider_is_elastic_then_plastic() {
        let b = BreakOut::constant(10.0).expect("valid");
        let mut e = SpringSlider::new(1000.0, b, 0.0).expect("valid");
        assert!((e.force(0.005, 0.0, 0.0) + 5.0).abs() < 1e-12);
        assert_eq!(e.state(0.005, 0.0, 0.0), SlipState::Stick);
        assert_eq!(e.force(0.02, 0.0, 0.0), -10.0);
        let travel = e.commit(0.02, 0.0, 0.0);
        assert!((travel - 0.01).abs() < 1e-15);
        assert!((e.slider_position() - 0.01).abs() < 1e-15);
        // Unloading is elastic from the new slider position.
        assert!((e.force(0.015, 0.0, 0.0) + 5.0).abs() < 1e-12);
        assert_eq!(e.commit(0.015, 0.0, 0.0), 0.0);
    }
}
