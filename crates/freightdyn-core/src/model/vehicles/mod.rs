//! The built-in vehicles: parameter sets and builders that return a [`Model`].
//!
//! * [`freight`]: the report's 5/9/11/17/19/23 DOF freight-car hierarchy (Table 2-1) from a
//!   [`FreightCarParams`], and the 3-DOF flexible wheelset;
//! * [`classic`]: Wickens' restrained wheelset, the rigid and the interconnected truck, the
//!   Cooperrider bogie;
//! * [`presets`]: the L&N hopper in its eight test configurations (report Table 4-1), the flat car,
//!   the report's linearisation cases (a), (b), (c).
//!
//! Builders take a parameter struct (serde, SI units), so Python, the benchmarks, the C ABI
//! (`fd_model_new_vehicle`) and any Rust caller build the same vehicles; [`vehicle`] builds a
//! built-in one by name.

pub mod classic;
pub mod freight;
pub mod params;
pub mod presets;
pub mod vertical;

mod build;

pub use classic::{
    cooperrider_bogie, interconnected_truck, restrained_wheelset, rigid_truck, CooperriderParams,
    InterconnectedTruckParams, RestrainedWheelsetParams, RigidTruckParams,
};
pub use freight::{build_car, flexible_wheelset, MODELS};
pub use params::{CarBodyParams, FreightCarParams, TruckParams, WheelsetParams};
pub use presets::{flat_car, ln_hopper, report_cases, LinearisationCase, ReportCaseOptions};
pub use vertical::{
    vertical_car, vertical_vehicle, VerticalCar, VerticalParams, VERTICAL_VEHICLES,
};

use crate::error::{CoreError, Result};
use crate::model::Model;

/// A built-in vehicle: its name, what it is, its configurations and whether it takes a model of
/// the freight-car family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltIn {
    /// Name, as [`vehicle`] takes it.
    pub name: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// Its configurations (1..=n; 1 for a single one).
    pub configurations: u32,
    /// Whether it is a freight car built as one of [`MODELS`].
    pub freight_car: bool,
}

/// The built-in vehicles.
pub const BUILT_IN: [BuiltIn; 6] = [
    BuiltIn {
        name: "ln-hopper",
        description: "L&N 80-ton open hopper, configurations 1-8 of the report's Table 4-1",
        configurations: 8,
        freight_car: true,
    },
    BuiltIn {
        name: "flat-car",
        description: "70-ton flat car on the same trucks: configuration 1 empty, 2 loaded",
        configurations: 2,
        freight_car: true,
    },
    BuiltIn {
        name: "restrained-wheelset",
        description: "Wickens' elastically restrained wheelset (2 DOF)",
        configurations: 1,
        freight_car: false,
    },
    BuiltIn {
        name: "rigid-truck",
        description: "two-axle truck with rigidly held wheelsets (2 DOF)",
        configurations: 1,
        freight_car: false,
    },
    BuiltIn {
        name: "interconnected-truck",
        description: "two wheelsets with shear and bending interconnection (4 DOF)",
        configurations: 1,
        freight_car: false,
    },
    BuiltIn {
        name: "cooperrider",
        description:
            "Cooperrider (1972) bogie, Kaas-Petersen (1986) form: 1 with flange, 2 without, 3 with flange \
             and Vermeulen-Johnson creep saturation (7 DOF)",
        configurations: 3,
        freight_car: false,
    },
];

/// The names of the built-in vehicles, comma-separated.
pub fn built_in_names() -> String {
    BUILT_IN.map(|b| b.name).join(", ")
}

fn find(name: &str) -> Result<&'static BuiltIn> {
    // "wickens-wheelset" is the command line's older name of the restrained wheelset.
    let name = if name == "wickens-wheelset" {
        "restrained-wheelset"
    } else {
        name
    };
    BUILT_IN.iter().find(|b| b.name == name).ok_or_else(|| {
        CoreError::InvalidArgument(format!(
            "unknown vehicle {name:?}; built-in vehicles: {}",
            built_in_names()
        ))
    })
}

fn check_config(b: &BuiltIn, config: u32) -> Result<()> {
    if config == 0 || config > b.configurations {
        return Err(CoreError::InvalidArgument(format!(
            "{} has configurations 1..{}, got {config}",
            b.name, b.configurations
        )));
    }
    Ok(())
}

/// The parameters of a built-in freight car (`"ln-hopper"` 1–8, `"flat-car"` 1 empty, 2 loaded).
///
/// # Errors
/// [`CoreError::InvalidArgument`] for an unknown name, a vehicle that is not a freight car, or a
/// configuration it does not have.
pub fn car_params(name: &str, config: u32) -> Result<FreightCarParams> {
    let b = find(name)?;
    if !b.freight_car {
        return Err(CoreError::InvalidArgument(format!(
            "{name:?} is not a freight car; freight cars: {}",
            BUILT_IN
                .iter()
                .filter(|b| b.freight_car)
                .map(|b| b.name)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    check_config(b, config)?;
    match b.name {
        "ln-hopper" => ln_hopper(config),
        _ => flat_car(config == 2),
    }
}

/// Build a built-in vehicle by name: `vehicle("ln-hopper", 6, "17dof")`, `vehicle("cooperrider",
/// 1, "")`, ... The freight cars take a model of [`MODELS`]; the others ignore `model` (give "").
///
/// # Errors
/// [`CoreError::InvalidArgument`] for an unknown vehicle, configuration or model.
pub fn vehicle(name: &str, config: u32, model: &str) -> Result<Model> {
    let b = find(name)?;
    check_config(b, config)?;
    if b.freight_car {
        return build_car(&car_params(b.name, config)?, model);
    }
    if !model.is_empty() {
        return Err(CoreError::InvalidArgument(format!(
            "{} has no model variants (got model {model:?}); models belong to the freight cars",
            b.name
        )));
    }
    match b.name {
        "restrained-wheelset" => restrained_wheelset(&RestrainedWheelsetParams::default()),
        "rigid-truck" => rigid_truck(&RigidTruckParams::default()),
        "interconnected-truck" => interconnected_truck(&InterconnectedTruckParams::default()),
        _ => cooperrider_bogie(&CooperriderParams {
            flange: config != 2,
            creep_saturation: config == 3,
        }),
    }
}

/// One of the report's linearisation cases by name (`"a"`, `"b"`, `"c"`) with default numbers.
///
/// # Errors
/// [`CoreError::InvalidArgument`] for another name.
pub fn report_case(name: &str) -> Result<LinearisationCase> {
    report_cases(&ReportCaseOptions::default())
        .into_iter()
        .find(|c| c.name == name)
        .ok_or_else(|| {
            CoreError::InvalidArgument(format!(
                "unknown linearisation case {name:?}; the report's cases are a, b, c"
            ))
        })
}

#[cfg(test)]
mod tests;
