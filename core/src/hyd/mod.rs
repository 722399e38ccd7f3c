//! Hydraulic components (SI units, gauge pressures, flow into a node
//! positive). Every component is an [`crate::model::Element`] over global
//! unknowns: pressure rows hold `(V/B) dp/dt - sum(flows in)`, so each flow
//! element adds `-(its flow into the node)` to the node's row; internal
//! states (line modes, spool positions, accumulator fluid volume) are
//! unknowns of their own. Tanks are nodes held at their pressure with
//! `Model::prescribe`. See docs/hydraulics.md for the equations.

pub mod accumulator;
pub mod bessel;
pub mod check_valve;
pub mod circuits;
pub mod directional_valve;
pub mod error;
pub mod fluid;
pub mod line;
pub mod line_exact;
pub mod load_holding_valve;
pub mod orifice;
pub mod pade_delay;
pub mod proportional_valve;
pub mod pump;
pub mod relief_valve;
pub mod smooth;
pub mod spool;
pub mod volume;

pub use accumulator::Accumulator;
pub use check_valve::{CheckValve, CheckValveParams};
pub use directional_valve::{Centre, DirectionalValve, DirectionalValveParams, PortOpenings};
pub use error::HydError;
pub use fluid::{BulkModulus, Fluid, P_ATM};
pub use line::{EndKind, LineEnd, LineModel, LineParams, TransmissionLine};
pub use load_holding_valve::{LoadHoldingValve, PilotReliefParams};
pub use orifice::{InertialOrifice, Opening, OpeningCurve, Orifice, OrificeLaw};
pub use pade_delay::PadeDelay;
pub use proportional_valve::{CommandDelay, ProportionalValve, nominal_area};
pub use pump::{PressureLimit, Pump, PumpFlow};
pub use relief_valve::{ReliefValve, ReliefValveParams};
pub use spool::{Spool, SpoolResponse};
pub use volume::{FixedVolume, capacitance_terms};

#[cfg(test)]
mod tests;
