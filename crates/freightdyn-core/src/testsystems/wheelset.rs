//! A four-state wheelset with one lateral friction slider: the **benchmark system** of the
//! integrators (not a vehicle model; the vehicle models implement [`SwitchedSystem`] themselves).
//!
//! States, in the second-order layout of [`SwitchedSystem::second_order_states`]: y \[m\], ψ \[rad\],
//! ẏ \[m/s\], ψ̇ \[rad/s\]. Linear creep (Kalker coefficients f₁₁ = f₂₂ = f
//! \[N\]), effective conicity λ, contact half-distance b \[m\], rolling radius r₀ \[m\], speed V \[m/s\],
//! lateral and yaw stiffness k_y \[N/m\], k_ψ \[N·m/rad\] to a fixed frame, a lateral slider of
//! break-out force F \[N\] between wheelset and frame, and a lateral forcing P·w(Ωt) \[N\] (a truck
//! forcer, as in the report's field tests) with w a triangle wave (no transcendental function per
//! stage) or a sine:
//!
//! m·ÿ = −(2f/V)·ẏ + 2f·ψ − k_y·y + P·w(Ωt) + f_s,
//! I·ψ̈ = −(2f·b·λ/r₀)·y − (2f·b²/V)·ψ̇ − k_ψ·ψ.
//!
//! While the slider sticks, ẏ = ÿ = 0 and the yaw equation runs on. The creep damping 2f/(V·m)
//! (about 800 1/s with the defaults) sets the explicit stability limit, h ≲ 3.5 ms; the system
//! reports no limit itself and the benchmark uses h = 0.2 ms.

use crate::elements::friction::{BreakOut, Slider, SlipState};
use crate::integrate::SwitchedSystem;
use std::f64::consts::PI;

/// Shape of the lateral forcing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Forcing {
    /// Triangle wave between −1 and 1, maximum at Ωt = 0.
    Triangle,
    /// cos(Ωt).
    Cosine,
}

/// Parameters of the benchmark wheelset (SI units); [`Default`] gives the values below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetParams {
    /// Wheelset mass m \[kg\] (a freight wheelset: ≈ 1250 kg).
    pub mass: f64,
    /// Yaw inertia I \[kg·m²\] (≈ 700 kg·m²).
    pub yaw_inertia: f64,
    /// Creep coefficient f = f₁₁ = f₂₂ \[N\] (≈ 10 MN).
    pub creep_coefficient: f64,
    /// Contact half-distance b \[m\] (0.7525 m).
    pub half_gauge: f64,
    /// Rolling radius r₀ \[m\] (0.4572 m, a 36 in wheel).
    pub rolling_radius: f64,
    /// Effective conicity λ \[-\] (0.05).
    pub conicity: f64,
    /// Forward speed V \[m/s\] (20 m/s).
    pub speed: f64,
    /// Lateral stiffness k_y \[N/m\] (2 MN/m).
    pub lateral_stiffness: f64,
    /// Yaw stiffness k_ψ \[N·m/rad\] (5 MN·m/rad).
    pub yaw_stiffness: f64,
    /// Forcing amplitude P \[N\] (20 kN).
    pub force_amplitude: f64,
    /// Forcing angular frequency Ω \[rad/s\] (2π·2 Hz).
    pub angular_frequency: f64,
    /// Forcing shape.
    pub forcing: Forcing,
    /// The lateral slider (break-out 5 kN).
    pub slider: Slider,
}

impl Default for WheelsetParams {
    fn default() -> Self {
        Self {
            mass: 1250.0,
            yaw_inertia: 700.0,
            creep_coefficient: 10.0e6,
            half_gauge: 0.7525,
            rolling_radius: 0.4572,
            conicity: 0.05,
            speed: 20.0,
            lateral_stiffness: 2.0e6,
            yaw_stiffness: 5.0e6,
            force_amplitude: 20.0e3,
            angular_frequency: 2.0 * PI * 2.0,
            forcing: Forcing::Triangle,
            slider: Slider::new(BreakOut::known_valid(5.0e3), SlipState::Stick),
        }
    }
}

/// The benchmark wheelset, with its equation coefficients computed once (no division per
/// right-hand side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchWheelset {
    params: WheelsetParams,
    slider: Slider,
    // Lateral: forces at rest = creep_yaw·ψ − k_y·y + P·w; acceleration adds −c_y·ẏ.
    creep_yaw: f64,
    lateral_stiffness: f64,
    lateral_damping: f64,
    inv_mass: f64,
    // Yaw acceleration = a_y·y + a_ψ·ψ + a_r·ψ̇.
    yaw_from_lateral: f64,
    yaw_from_yaw: f64,
    yaw_from_rate: f64,
    cycles_per_second: f64,
}

impl BenchWheelset {
    /// The wheelset of `params`, its slider in the state `params.slider` has.
    pub fn new(params: &WheelsetParams) -> Self {
        let p = params;
        let f2 = 2.0 * p.creep_coefficient;
        Self {
            params: *p,
            slider: p.slider,
            creep_yaw: f2,
            lateral_stiffness: p.lateral_stiffness,
            lateral_damping: f2 / p.speed,
            inv_mass: 1.0 / p.mass,
            yaw_from_lateral: -f2 * p.half_gauge * p.conicity / p.rolling_radius / p.yaw_inertia,
            yaw_from_yaw: -p.yaw_stiffness / p.yaw_inertia,
            yaw_from_rate: -f2 * p.half_gauge * p.half_gauge / p.speed / p.yaw_inertia,
            cycles_per_second: p.angular_frequency * (0.5 / PI),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &WheelsetParams {
        &self.params
    }

    /// The lateral slider.
    pub fn slider(&self) -> &Slider {
        &self.slider
    }

    #[inline]
    fn drive(&self, t: f64) -> f64 {
        let w = match self.params.forcing {
            Forcing::Triangle => {
                // Fractional part by truncation (one conversion instruction, no libm call).
                let p = t * self.cycles_per_second;
                let mut frac = p - (p as i64) as f64;
                if frac < 0.0 {
                    frac += 1.0;
                }
                4.0 * (frac - 0.5).abs() - 1.0
            }
            Forcing::Cosine => (self.params.angular_frequency * t).cos(),
        };
        self.params.force_amplitude * w
    }

    /// Lateral forces on the wheelset except the slider's, at zero lateral velocity \[N\].
    #[inline]
    fn lateral_at_rest(&self, t: f64, y: &[f64]) -> f64 {
        self.creep_yaw * y[PSI] - self.lateral_stiffness * y[Y] + self.drive(t)
    }
}

/// Index of the lateral displacement y \[m\].
pub const Y: usize = 0;
/// Index of the yaw angle ψ \[rad\].
pub const PSI: usize = 1;
/// Index of the lateral velocity ẏ \[m/s\].
pub const Y_RATE: usize = 2;
/// Index of the yaw rate ψ̇ \[rad/s\].
pub const PSI_RATE: usize = 3;

impl Default for BenchWheelset {
    fn default() -> Self {
        Self::new(&WheelsetParams::default())
    }
}

impl SwitchedSystem for BenchWheelset {
    fn dim(&self) -> usize {
        4
    }

    fn event_count(&self) -> usize {
        1
    }

    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) {
        let (lat, yaw, lat_rate, yaw_rate) = (y[Y], y[PSI], y[Y_RATE], y[PSI_RATE]);
        d[PSI] = yaw_rate;
        d[PSI_RATE] =
            self.yaw_from_lateral * lat + self.yaw_from_yaw * yaw + self.yaw_from_rate * yaw_rate;
        if self.slider.state() == SlipState::Stick {
            d[Y] = 0.0;
            d[Y_RATE] = 0.0;
        } else {
            let rest = self.creep_yaw * yaw - self.lateral_stiffness * lat + self.drive(t);
            let fs = self.slider.force(-rest, t, 0.0);
            d[Y] = lat_rate;
            d[Y_RATE] = (rest - self.lateral_damping * lat_rate + fs) * self.inv_mass;
        }
    }

    #[inline(always)]
    fn events(&self, t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = self
            .slider
            .event_value(y[Y_RATE], -self.lateral_at_rest(t, y), t, 0.0);
    }

    fn on_event(&mut self, _index: usize, t: f64, y: &mut [f64]) {
        let hold = -self.lateral_at_rest(t, y);
        self.slider.switch(hold, t, 0.0);
        y[Y_RATE] = 0.0;
    }

    #[inline(always)]
    fn end_step(&mut self, t: f64, y: &mut [f64], inspect: bool) {
        if !inspect {
            return;
        }
        let hold = -self.lateral_at_rest(t, y);
        if self.slider.update(y[Y_RATE], hold, t, 0.0) && self.slider.state() == SlipState::Stick {
            y[Y_RATE] = 0.0;
        }
    }

    fn second_order_states(&self) -> usize {
        2
    }
}

/// The benchmark wheelset (its default parameters, a lateral rigid slider and linear creep) as a
/// model description, for the tests that run it through the compiled model.
#[cfg(test)]
pub(crate) const BENCH_WHEELSET_TOML: &str = r#"
name = "benchmark wheelset"

[[bodies]]
name = "ws"
dofs = [{ kind = "lateral", inertia = 1250.0 }, { kind = "yaw", inertia = 700.0 }]

[[elements]]
type = "spring"
name = "ky"
deflection = { "ws.lateral" = 1.0 }
stiffness = 2.0e6

[[elements]]
type = "spring"
name = "kpsi"
deflection = { "ws.yaw" = 1.0 }
stiffness = 5.0e6

[[elements]]
type = "coulomb_friction"
name = "slider"
deflection = { "ws.lateral" = 1.0 }
break_out = 5.0e3

[[elements]]
type = "wheel_rail"
name = "contact"
lateral = { "ws.lateral" = 1.0 }
yaw = { "ws.yaw" = 1.0 }
creep = { f11 = 10.0e6, f22 = 10.0e6 }
conicity = 0.05
rolling_radius = 0.4572
contact_half_spacing = 0.7525
"#;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{FixedStep, Integrator, Method, Sample};
    use crate::CancelToken;

    #[test]
    fn slider_sticks_and_slips_every_forcing_cycle() {
        let mut w = BenchWheelset::default();
        let h = 2e-4;
        let mut it =
            Integrator::new(FixedStep::new(Method::Rk4Events, h).expect("valid"), &w).expect("ok");
        let mut y = [0.0; 4];
        let mut sticks = 0usize;
        let mut last = SlipState::Stick;
        let mut obs = |_k: Sample, _t: f64, _y: &[f64], s: &BenchWheelset| {
            let now = s.slider().state();
            if now == SlipState::Stick && last != SlipState::Stick {
                sticks += 1;
            }
            last = now;
        };
        // Two seconds: four forcing cycles, two sticks per cycle.
        let stats = it
            .run(&mut w, 0.0, &mut y, 10_000, &CancelToken::new(), &mut obs)
            .expect("runs");
        assert!(sticks >= 6, "sticks {sticks}, events {}", stats.events);
        assert!(y.iter().all(|v| v.is_finite()));
        assert!(
            y[0].abs() < 0.05,
            "lateral displacement stays small: {}",
            y[0]
        );
    }
}
