//! The wheel/rail element of a wheelset: its nonlinear force law ([`law`]: per-wheel contact,
//! normal forces, creepages with spin, creep forces by a chosen law, flange), its geometry and the
//! describing functions of tabulated geometry ([`geometry`]), the creep laws ([`creep`]), and its
//! linear gains ([`wheel_rail_gains`], the force law's derivatives at the centred position).

pub mod creep;
pub mod creep_df;
pub mod geometry;
pub mod inputs;
pub mod law;

pub use creep::{vermeulen_johnson, ResolvedCreepLaw};
pub use creep_df::{
    wheel_gain, wheel_gain_gaussian, wheel_rail_gains_saturated, CreepGains, CreepMotion,
    WheelCreepGain,
};
pub use geometry::{geometry_gains, GeometryGains, WheelContact};
pub use inputs::{InputGains, LATERAL_INPUTS};
pub use law::{
    ContactDetail, RollingSpeed, TrackInputs, WheelLoads, WheelRailLaw, WheelsetForces,
    WheelsetState,
};

use crate::model::CreepCoefficients;

/// Wheel/rail parameters of one wheelset (creep scale applied).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelRailParams {
    /// Creep coefficients of each wheel, scaled.
    pub creep: CreepCoefficients,
    /// Effective conicity λ \[-\].
    pub conicity: f64,
    /// Rolling radius r₀ \[m\].
    pub rolling_radius: f64,
    /// Half contact spacing l \[m\].
    pub contact_half_spacing: f64,
    /// k_gy \[N/m\].
    pub gravitational_stiffness: f64,
    /// k_gψ \[N·m/rad\].
    pub gravitational_yaw_stiffness: f64,
    /// d(δ_R − δ_L)/dy \[rad/m\].
    pub contact_angle_slope: f64,
    /// dφ_w/dy \[rad/m\].
    pub roll_slope: f64,
}

/// Stiffness and damping blocks of a wheelset in its (y, ψ, ϑ) coordinates at speed V:
/// Q = −K_w·\[y, ψ, ϑ\] − C_w·\[ẏ, ψ̇, ϑ̇\]. With relative wheel rotation ϑ (right wheel +ϑ/2) the
/// longitudinal creepages are ξ_R,L = ∓(λy/r₀ + lψ̇/V + r₀ϑ̇/(2V)), so ϑ takes the generalised force
/// Q_ϑ = (r₀/2)(F_xL − F_xR); the ϑ row and column are zero when the element has no torsion DOF.
pub fn wheel_rail_gains(p: &WheelRailParams, speed: f64) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let c = p.creep;
    let (l, r0, lam, v) = (p.contact_half_spacing, p.rolling_radius, p.conicity, speed);
    let spin = p.contact_angle_slope / r0;
    let lateral_rate = 1.0 - r0 * p.roll_slope;
    let k = [
        [p.gravitational_stiffness - c.f23 * spin, -2.0 * c.f22, 0.0],
        [
            2.0 * c.f11 * l * lam / r0 - c.f33 * spin,
            2.0 * c.f23 + p.gravitational_yaw_stiffness,
            0.0,
        ],
        [c.f11 * lam, 0.0, 0.0],
    ];
    let d = [
        [2.0 * c.f22 * lateral_rate / v, 2.0 * c.f23 / v, 0.0],
        [
            -2.0 * c.f23 * lateral_rate / v,
            (2.0 * c.f11 * l * l + 2.0 * c.f33) / v,
            c.f11 * l * r0 / v,
        ],
        [0.0, c.f11 * l * r0 / v, c.f11 * r0 * r0 / (2.0 * v)],
    ];
    (k, d)
}

#[cfg(test)]
pub(crate) mod tests;
