//! Load handling in the machine format: a payload that the machine picks up
//! and sets down at a node (`[[payloads]]`, docs/machine-format.md), and how
//! its mass is known at each instant: carried at its rated mass, an input in
//! kg (a scenario, or the load-cell channel that drives that input), or a
//! list of lifts. A run with telemetry and no load cell estimates the lifts
//! from the chamber pressures (`twin::payload`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::model::{Interpolation, Signal, SignalError};

/// One lift: the payload's weight passes onto the machine over the transfer
/// time from `pick_up_s` and back to the ground over the transfer time from
/// `set_down_s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LiftSpec {
    /// Start of the pick-up, s; none: carried from the start.
    #[serde(default)]
    pub pick_up_s: Option<f64>,
    /// Start of the set-down, s; none: carried to the end.
    #[serde(default)]
    pub set_down_s: Option<f64>,
    /// Mass carried, kg.
    pub mass_kg: f64,
}

/// How the payload's mass is known.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum PayloadMassSpec {
    /// Carried at the rated mass throughout.
    #[default]
    Rated,
    /// An input in kg: its scenario, or the telemetry channel that drives
    /// it (a load cell, e.g. `payload_kg`).
    Input {
        /// The input's id.
        input: String,
    },
    /// Lifts at given times (a scenario of pick-ups and set-downs).
    Lifts {
        /// The lifts, in time order, not overlapping.
        lifts: Vec<LiftSpec>,
    },
}

/// A payload picked up and set down at a structural node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    /// Name, unique among elements and components.
    pub id: String,
    /// The structural node that carries it (hook, fork, grapple).
    pub node: String,
    /// Rated mass, kg (the machine's rated load at this node).
    pub rated_mass_kg: f64,
    /// Principal moments of inertia at the rated mass about the node, node
    /// triad, kg m^2; they scale with the carried mass.
    #[serde(default)]
    pub inertia_kg_m2: [f64; 3],
    /// How its mass is known (default: rated mass throughout).
    #[serde(default)]
    pub mass: PayloadMassSpec,
    /// Time over which the weight passes between ground and machine, s.
    #[serde(default = "default_transfer")]
    pub transfer_s: f64,
    /// With a duty cycle that has chamber pressures but no load-cell
    /// channel for this payload, estimate the lifts from them (default).
    #[serde(default = "yes")]
    pub estimate: bool,
    /// Estimate with the balance of the measured motion (the inertia of the
    /// motion the strokes impose, the seals' friction at the measured
    /// speed, samples weighed by their scatter) instead of the static one:
    /// for machines that accelerate much while carrying (default: false).
    #[serde(default)]
    pub dynamic: bool,
}

fn default_transfer() -> f64 {
    0.5
}

fn yes() -> bool {
    true
}

/// A lift with both ends resolved to times (what estimation reports).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lift {
    /// Start of the pick-up, s (`-inf`: carried from the start).
    pub pick_up_s: f64,
    /// Start of the set-down, s (`inf`: carried to the end).
    pub set_down_s: f64,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// Why a list of lifts is not a mass history.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum LiftError {
    /// A time or mass is not finite, or a mass is negative.
    #[error("lift {index}: {field} must be a finite, non-negative number, got {value}")]
    Invalid {
        /// Lift index.
        index: usize,
        /// Field name.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A lift starts before the previous one has ended, or ends before it is picked up.
    #[error(
        "lift {index}: the lifts must follow each other in time, each transfer ({transfer_s} s) finished before the next begins"
    )]
    Overlap {
        /// Lift index.
        index: usize,
        /// Transfer time, s.
        transfer_s: f64,
    },
    /// The table could not be made.
    #[error("lifts: {0}")]
    Signal(#[from] SignalError),
}

impl From<&LiftSpec> for Lift {
    fn from(l: &LiftSpec) -> Self {
        Lift {
            pick_up_s: l.pick_up_s.unwrap_or(f64::NEG_INFINITY),
            set_down_s: l.set_down_s.unwrap_or(f64::INFINITY),
            mass_kg: l.mass_kg,
        }
    }
}

/// The mass history of `lifts` (kg against s): zero between lifts, a
/// smoothstep `3 s^2 - 2 s^3` over `transfer_s` at each pick-up and
/// set-down (C1, so the integrator sees no jump in the load).
pub fn lifts_signal(lifts: &[Lift], transfer_s: f64) -> Result<Signal, LiftError> {
    if !(transfer_s.is_finite() && transfer_s > 0.0) {
        return Err(LiftError::Invalid {
            index: 0,
            field: "transfer_s",
            value: transfer_s,
        });
    }
    let (mut t, mut y) = (Vec::new(), Vec::new());
    let mut start_mass = 0.0;
    let mut free_from = f64::NEG_INFINITY;
    for (index, l) in lifts.iter().enumerate() {
        if !(l.mass_kg.is_finite() && l.mass_kg >= 0.0) {
            return Err(LiftError::Invalid {
                index,
                field: "mass_kg",
                value: l.mass_kg,
            });
        }
        for (field, value) in [("pick_up_s", l.pick_up_s), ("set_down_s", l.set_down_s)] {
            if value.is_nan() {
                return Err(LiftError::Invalid { index, field, value });
            }
        }
        let overlap = LiftError::Overlap { index, transfer_s };
        if l.pick_up_s.is_finite() {
            if l.pick_up_s < free_from {
                return Err(overlap);
            }
            t.extend([l.pick_up_s, l.pick_up_s + transfer_s]);
            y.extend([0.0, l.mass_kg]);
        } else if index == 0 {
            // carried from the start: the table's first value holds before it
            start_mass = l.mass_kg;
        } else {
            return Err(overlap);
        }
        if l.set_down_s.is_finite() {
            if l.set_down_s < l.pick_up_s + transfer_s {
                return Err(overlap);
            }
            t.extend([l.set_down_s, l.set_down_s + transfer_s]);
            y.extend([l.mass_kg, 0.0]);
            free_from = l.set_down_s + transfer_s;
        } else {
            if index + 1 != lifts.len() {
                return Err(LiftError::Overlap {
                    index: index + 1,
                    transfer_s,
                });
            }
            free_from = f64::INFINITY;
        }
    }
    if t.is_empty() {
        return Ok(Signal::constant(start_mass));
    }
    Ok(Signal::table(t, y, Interpolation::Smoothstep)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lift(p: f64, s: f64, m: f64) -> Lift {
        Lift {
            pick_up_s: p,
            set_down_s: s,
            mass_kg: m,
        }
    }

    /// Two lifts: zero between them, full mass while carried, half the mass
    /// at the middle of each transfer (smoothstep), zero slope at its ends.
    #[test]
    fn lifts_give_smooth_pick_up_and_set_down() {
        let s = lifts_signal(&[lift(1.0, 3.0, 800.0), lift(5.0, 7.0, 400.0)], 0.5).unwrap();
        let cases = [
            (0.0, 0.0),
            (1.25, 400.0),
            (2.0, 800.0),
            (3.25, 400.0),
            (4.0, 0.0),
            (6.0, 400.0),
            (7.25, 200.0),
            (9.0, 0.0),
        ];
        for (t, m) in cases {
            assert!((s.value(t) - m).abs() < 1e-9, "m({t}) = {} != {m}", s.value(t));
        }
        let (_, rate) = s.value_and_rate(1.5);
        assert!(rate.abs() < 1e-9, "slope at the end of the transfer {rate}");
    }

    /// Carried from the start and to the end; constant without transfers.
    #[test]
    fn open_ended_lifts() {
        let s = lifts_signal(&[lift(f64::NEG_INFINITY, 2.0, 900.0)], 0.5).unwrap();
        assert_eq!(s.value(0.0), 900.0);
        assert_eq!(s.value(3.0), 0.0);
        let s = lifts_signal(&[lift(f64::NEG_INFINITY, f64::INFINITY, 700.0)], 0.5).unwrap();
        assert_eq!(s, Signal::constant(700.0));
        let s = lifts_signal(&[lift(1.0, f64::INFINITY, 700.0)], 0.5).unwrap();
        assert_eq!(s.value(10.0), 700.0);
    }

    /// Overlapping lifts and negative masses are named.
    #[test]
    fn bad_lifts_are_named() {
        let e = lifts_signal(&[lift(1.0, 3.0, 800.0), lift(3.2, 5.0, 400.0)], 0.5).unwrap_err();
        assert_eq!(
            e,
            LiftError::Overlap {
                index: 1,
                transfer_s: 0.5
            }
        );
        let e = lifts_signal(&[lift(1.0, 1.2, 800.0)], 0.5).unwrap_err();
        assert_eq!(
            e,
            LiftError::Overlap {
                index: 0,
                transfer_s: 0.5
            }
        );
        let e = lifts_signal(&[lift(1.0, 3.0, -1.0)], 0.5).unwrap_err();
        assert!(e.to_string().contains("mass_kg"), "{e}");
    }
}
