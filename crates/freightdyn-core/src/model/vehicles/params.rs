//! Parameter sets of the built-in vehicles (SI units; serde, the exchange format with Python).

use crate::error::{CoreError, Result};
use crate::model::ConstraintFunctions;
use serde::{Deserialize, Serialize};

/// One wheelset and its wheel/rail contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsetParams {
    /// Wheelset mass \[kg\].
    pub mass: f64,
    /// Yaw (and roll) moment of inertia about its centre \[kg·m²\].
    pub yaw_inertia: f64,
    /// Polar moment of inertia of one wheel about the axle \[kg·m²\].
    pub wheel_polar_inertia: f64,
    /// Torsional stiffness between the two wheels \[N·m/rad\].
    pub axle_torsional_stiffness: f64,
    /// Centred rolling radius r₀ \[m\].
    pub rolling_radius: f64,
    /// Half the lateral distance of the contact points l \[m\].
    pub contact_half_spacing: f64,
    /// Effective conicity λ \[-\] (for information when `geometry` is given).
    pub conicity: f64,
    /// Longitudinal creep coefficient per wheel f11 \[N\].
    pub f11: f64,
    /// Lateral creep coefficient per wheel f22 \[N\].
    pub f22: f64,
    /// Lateral/spin creep coefficient per wheel f23 \[N·m\].
    #[serde(default)]
    pub f23: f64,
    /// Spin creep coefficient per wheel f33 \[N·m²\].
    #[serde(default)]
    pub f33: f64,
    /// Factor on all creep coefficients \[-\].
    #[serde(default = "one")]
    pub creep_scale: f64,
    /// Lateral gravitational stiffness k_gy \[N/m\] (for information when `geometry` is given).
    #[serde(default)]
    pub gravitational_stiffness: f64,
    /// Gravitational yaw stiffness k_gψ \[N·m/rad\] (usually < 0).
    #[serde(default)]
    pub gravitational_yaw_stiffness: f64,
    /// Slope of the contact-angle difference d(δ_R − δ_L)/dy \[rad/m\] (for information when
    /// `geometry` is given).
    #[serde(default)]
    pub contact_angle_slope: f64,
    /// Slope of the wheelset roll constraint dφ_w/dy \[rad/m\] (for information when `geometry` is
    /// given).
    #[serde(default)]
    pub roll_slope: f64,
    /// Tabulated constraint functions: when given, the linearisation takes conicity,
    /// gravitational stiffness and the two slopes from their describing functions at the
    /// operating amplitude.
    #[serde(default)]
    pub geometry: Option<ConstraintFunctions>,
}

fn one() -> f64 {
    1.0
}

/// One three-piece truck (two side frames, a bolster, two wheelsets).
///
/// The friction of the wedges, the centerplate and the side bearings may each have a stiffness in
/// series with its slider (`*_stick_stiffness`, a Jenkins element: the joint sticks elastically
/// until its force reaches the break-out); 0 means a rigid slider. The lateral wedge break-out
/// may follow the wedge load (`lateral_friction_coefficient` with `lateral_wedge_load_share`):
/// see [`TruckParams::lateral_friction_coefficient`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruckParams {
    /// Half wheelbase b \[m\].
    pub half_wheelbase: f64,
    /// Mass of one side frame \[kg\].
    pub side_frame_mass: f64,
    /// Lateral distance of each side frame from the truck centre d_sf \[m\].
    pub side_frame_half_spacing: f64,
    /// Yaw inertia of side frames and bolster about the truck centre, without wheelsets \[kg·m²\].
    pub frame_yaw_inertia: f64,
    /// Warp (side frame to bolster squaring) stiffness \[N·m/rad\].
    pub warp_stiffness: f64,
    /// Break-out moment of the friction wedges against warp \[N·m\].
    pub warp_friction: f64,
    /// Lateral stiffness between truck (side frames) and bolster/body \[N/m\].
    pub lateral_stiffness: f64,
    /// Break-out force of the friction wedges in lateral \[N\] (the constant part when the
    /// break-out follows the wedge load).
    pub lateral_friction: f64,
    /// Viscous lateral damping, if any \[N·s/m\].
    pub lateral_damping: f64,
    /// Roll stiffness of the spring nests under the body \[N·m/rad\].
    pub roll_stiffness: f64,
    /// Break-out moment of the wedges against body roll \[N·m\].
    pub roll_friction: f64,
    /// Centerplate bowl radius \[m\].
    pub centerplate_radius: f64,
    /// Centerplate friction coefficient μ \[-\] (dry ~0.3, lubricated ~0.1).
    pub centerplate_friction: f64,
    /// Preload of each side bearing \[N\].
    pub side_bearing_preload: f64,
    /// Lateral distance of each side bearing from the truck centre \[m\].
    pub side_bearing_arm: f64,
    /// Side-bearing friction coefficient \[-\].
    pub side_bearing_friction: f64,
    /// Wheelset-to-side-frame lateral stiffness per wheelset \[N/m\] (generalized truck only).
    pub primary_lateral_stiffness: f64,
    /// Wheelset-to-side-frame yaw stiffness per wheelset \[N·m/rad\] (generalized truck only).
    pub primary_yaw_stiffness: f64,
    /// Stiffness in series with the warp friction \[N·m/rad\] (0: rigid slider).
    #[serde(default)]
    pub warp_stick_stiffness: f64,
    /// Stiffness in series with the lateral wedge friction \[N/m\] (0: rigid slider).
    #[serde(default)]
    pub lateral_stick_stiffness: f64,
    /// Stiffness in series with the roll wedge friction \[N·m/rad\] (0: rigid slider).
    #[serde(default)]
    pub roll_stick_stiffness: f64,
    /// Torsional stiffness in series with the centerplate friction moment \[N·m/rad\] (0: rigid).
    #[serde(default)]
    pub centerplate_stick_stiffness: f64,
    /// Torsional stiffness in series with the side-bearing friction moment \[N·m/rad\] (0: rigid).
    #[serde(default)]
    pub side_bearing_stick_stiffness: f64,
    /// Wedge friction coefficient μ \[-\] for a load-dependent lateral break-out; 0 keeps the
    /// break-out constant. With μ > 0 the lateral wedges of each side carry the normal load
    /// N = N₀ + k_N·d, where N₀ = `lateral_wedge_load` and d is the compression of that side's
    /// spring nest under body roll (k_N = `lateral_wedge_load_share` × the nest stiffness); the
    /// break-out is `lateral_friction` + μ·max(N, 0) per side (half of each per side).
    #[serde(default)]
    pub lateral_friction_coefficient: f64,
    /// Static normal load of the lateral wedges of one side N₀ \[N\].
    #[serde(default)]
    pub lateral_wedge_load: f64,
    /// Wedge load per unit spring-nest compression of one side, as a fraction of the nest's
    /// vertical stiffness \[-\] (the wedge springs' share of the nest).
    #[serde(default)]
    pub lateral_wedge_load_share: f64,
}

/// The car body (with its lading and the bolsters, which move with it laterally).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarBodyParams {
    /// Body mass with lading and bolsters \[kg\].
    pub mass: f64,
    /// Roll inertia about its centre of gravity \[kg·m²\].
    pub roll_inertia: f64,
    /// Yaw inertia about its centre of gravity \[kg·m²\].
    pub yaw_inertia: f64,
    /// Half the distance between truck centres L \[m\].
    pub truck_half_spacing: f64,
    /// Height of the centerplates below the body's centre of gravity h \[m\].
    pub centerplate_depth: f64,
    /// Distance of each half's centre from the body centre in the two-mass model a \[m\].
    pub half_mass_offset: f64,
    /// Stiffness against relative yaw of the two halves \[N·m/rad\].
    pub bending_stiffness: f64,
    /// Stiffness against relative roll of the two halves \[N·m/rad\].
    pub torsional_stiffness: f64,
}

/// A complete freight car: car body, two identical trucks, four identical wheelsets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreightCarParams {
    /// Identifier, e.g. `"ln-hopper/6"`.
    pub name: String,
    /// What it is and where the numbers come from.
    pub description: String,
    /// Wheelset and contact parameters.
    pub wheelset: WheelsetParams,
    /// Truck parameters.
    pub truck: TruckParams,
    /// Car-body parameters.
    pub body: CarBodyParams,
}

impl FreightCarParams {
    /// Read from JSON text (the Python exchange format).
    pub fn from_json(text: &str) -> Result<FreightCarParams> {
        serde_json::from_str(text)
            .map_err(|e| CoreError::InvalidArgument(format!("cannot read car parameters: {e}")))
    }

    /// Write as JSON text.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self)
            .map_err(|e| CoreError::InvalidArgument(format!("cannot write car parameters: {e}")))
    }
}
