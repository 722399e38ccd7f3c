//! A run's summary: drive modes, model-vs-measured fit per sensor, stress
//! extremes and damage per hot spot.

use hydrotwin_core::fatigue::{DamageModel, FatigueAccumulator, catalogue};
use hydrotwin_core::twin::RunOutput;
use serde::{Deserialize, Serialize};

use super::fatigue::HYSTERESIS_MPA;

/// Fit of one sensor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct SensorSummary {
    pub sensor: String,
    pub quantity: String,
    pub channel: String,
    pub unit: String,
    pub rms_error: f64,
    pub max_error: f64,
    pub samples: usize,
}

/// Stress and damage of one hot spot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct HotSpotSummary {
    pub id: String,
    pub element: String,
    /// S-N curve, `catalogue:class`.
    pub curve: String,
    pub scf: f64,
    pub max_stress_mpa: f64,
    pub min_stress_mpa: f64,
    /// Miner damage of this duty cycle counted on its own (residue as half cycles).
    pub run_damage: f64,
    /// The asset's damage at this hot spot after this duty cycle was counted
    /// in time order (prior damage included); set when the run is done.
    pub asset_damage: Option<f64>,
}

/// The summary stored with a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct RunSummary {
    pub machine: String,
    pub samples: usize,
    pub simulated_time_s: f64,
    pub wall_time_s: f64,
    pub steps: usize,
    /// Input id -> what drove it (valve, pressure, stroke, signal, scenario).
    pub drive_modes: Vec<(String, String)>,
    pub sensors: Vec<SensorSummary>,
    pub hot_spots: Vec<HotSpotSummary>,
}

impl RunSummary {
    /// The summary of a run output (damage of the run alone per hot spot).
    pub fn of(machine: &str, output: &RunOutput) -> Result<Self, String> {
        let hot_spots = output
            .hot_spots
            .iter()
            .map(|h| {
                let curve = catalogue::curve(&h.curve).map_err(|e| format!("hot spot {}: {e}", h.name))?;
                let mut acc = FatigueAccumulator::new(DamageModel::plain(curve), HYSTERESIS_MPA)
                    .map_err(|e| format!("hot spot {}: {e}", h.name))?;
                let mpa: Vec<f64> = h.stress_pa.iter().map(|s| s * 1e-6).collect();
                acc.feed(&mpa).map_err(|e| format!("hot spot {}: {e}", h.name))?;
                let report = acc.report().map_err(|e| format!("hot spot {}: {e}", h.name))?;
                Ok(HotSpotSummary {
                    id: h.name.clone(),
                    element: h.element.clone(),
                    curve: h.curve.clone(),
                    scf: h.scf,
                    max_stress_mpa: mpa.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    min_stress_mpa: mpa.iter().copied().fold(f64::INFINITY, f64::min),
                    run_damage: report.damage(),
                    asset_damage: None,
                })
            })
            .collect::<Result<_, String>>()?;
        Ok(RunSummary {
            machine: machine.to_string(),
            samples: output.time_s.len(),
            simulated_time_s: output.time_s.last().copied().unwrap_or(0.0),
            wall_time_s: output.wall_time_s,
            steps: output.report.steps,
            drive_modes: output
                .drive_modes
                .iter()
                .map(|(id, m)| (id.clone(), format!("{m:?}").to_lowercase()))
                .collect(),
            sensors: output
                .sensors
                .iter()
                .map(|f| SensorSummary {
                    sensor: f.sensor.clone(),
                    quantity: f.quantity.clone(),
                    channel: f.channel.clone(),
                    unit: f.unit.clone(),
                    rms_error: f.rms_error,
                    max_error: f.max_error,
                    samples: f.samples,
                })
                .collect(),
            hot_spots,
        })
    }
}
