//! Sensors in a machine description: a model quantity compared with a
//! telemetry channel (DESIGN.md, "Machines"); every run reports the fit.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::build::Quantity;
use super::fault::Faults;
use crate::units::Unit;

/// A sensor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Unique id, e.g. `p-lift-a`.
    pub id: String,
    /// The model quantity (an output column name, e.g. `p_lift-a_bar`,
    /// `lift-cylinder_stroke_mm`).
    pub quantity: String,
    /// The telemetry channel it measures, with its unit suffix, e.g. `p_lift_a_bar`.
    pub channel: String,
}

/// A resolved sensor.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensor {
    /// Sensor id.
    pub id: String,
    /// Index into the machine's quantities.
    pub quantity: usize,
    /// Channel name.
    pub channel: String,
    /// Unit of the channel.
    pub unit: Unit,
}

/// Resolves every sensor against the machine's quantities.
pub(super) fn sensors(specs: &[SensorSpec], quantities: &[Quantity], faults: &mut Faults) -> Vec<Sensor> {
    let mut out = Vec::new();
    for (i, s) in specs.iter().enumerate() {
        let location = format!("sensors[{i}] ({})", s.id);
        let quantity = quantities.iter().position(|q| q.name == s.quantity);
        if quantity.is_none() {
            faults.push(
                &location,
                format!(
                    "quantity \"{}\" is not an output of the machine (see `hydrotwin simulate --outputs`)",
                    s.quantity
                ),
            );
        }
        let unit = match Unit::split_suffix(&s.channel) {
            None => {
                faults.push(
                    &location,
                    format!(
                        "channel \"{}\" does not end in a unit suffix such as _bar, _mm or _pct",
                        s.channel
                    ),
                );
                None
            }
            Some((_, u)) => Some(u),
        };
        if let (Some(u), Some((_, qu))) = (unit, Unit::split_suffix(&s.quantity))
            && u.dimension() != qu.dimension()
        {
            faults.push(
                &location,
                format!(
                    "channel \"{}\" is in {}, quantity \"{}\" in {}: not the same kind of value",
                    s.channel,
                    u.suffix(),
                    s.quantity,
                    qu.suffix()
                ),
            );
        }
        if let (Some(quantity), Some(unit)) = (quantity, unit) {
            out.push(Sensor {
                id: s.id.clone(),
                quantity,
                channel: s.channel.clone(),
                unit,
            });
        }
    }
    out
}
