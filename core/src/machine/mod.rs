//! Machine descriptions: one file (JSON or TOML) per machine holding its
//! structure, hydraulic circuit, inputs and run settings; loading checks it
//! completely and names every fault; building turns it into a [`Model`]
//! (see `docs/machine-format.md`).
//!
//! [`Model`]: crate::model::Model

mod build;
pub mod builtin;
pub mod calibration;
pub mod components;
mod compose;
pub mod cylinder;
mod description;
mod fault;
mod hot_spot;
pub mod hydraulics;
mod input;
mod load;
pub mod payload;
mod sensor;
pub mod structure;
mod value_path;

pub use build::{
    BuildOptions, CylinderModel, Machine, MachineCylinder, MachineInput, MachinePayload, PressureNode, Quantity,
    QuantitySource, STROKE_ROD_STIFFENING, StructuralNode,
};
pub use compose::{ComposeError, FileOrigin};
pub use description::{IntegratorSpec, MachineDescription, SimulationSpec};
pub use fault::{Fault, Faults, MachineError};
pub use hot_spot::HotSpotSpec;
pub use input::{InputSpec, InterpolationSpec, ScenarioSpec};
pub use load::Format;
pub use sensor::{Sensor, SensorSpec};

#[cfg(test)]
mod tests;
