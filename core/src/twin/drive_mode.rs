//! How each input of a run is driven (DESIGN.md, "Driving from
//! telemetry"): by a recorded valve command, pressure or stroke, or by the
//! machine's own scenario.

use crate::machine::Machine;
use crate::units::Dimension;

use super::duty_cycle::DutyCycle;

/// What drives an input during a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveMode {
    /// A recorded valve spool command (a ratio channel, `_pct`/`_frac`).
    Valve,
    /// A recorded pressure (`_bar`, `_mpa`, ...).
    Pressure,
    /// A recorded stroke or rod length (`_mm`, `_m`).
    Stroke,
    /// Another recorded signal (pump flow, load factor, ...).
    Signal,
    /// The machine's own scenario (no channel of the duty cycle drives it).
    Scenario,
}

/// The drive mode of every input of the machine, in input order.
pub fn drive_modes(machine: &Machine, duty: Option<&DutyCycle>) -> Vec<(String, DriveMode)> {
    machine
        .inputs
        .iter()
        .map(|input| {
            let driven = match (&input.channel, duty) {
                (Some(c), Some(d)) => d.channel(c).is_some(),
                _ => false,
            };
            let mode = if !driven {
                DriveMode::Scenario
            } else {
                match input.unit.dimension() {
                    Dimension::Ratio => DriveMode::Valve,
                    Dimension::Pressure => DriveMode::Pressure,
                    Dimension::Length => DriveMode::Stroke,
                    _ => DriveMode::Signal,
                }
            };
            (input.id.clone(), mode)
        })
        .collect()
}
