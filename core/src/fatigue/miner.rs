//! Palmgren-Miner linear damage accumulation, D = sum n_i / N_i.
//!
//! Closed cycles and residue cycles go to two separate accumulators: the
//! closed one is persisted and grows as counting resumes; the residue one is
//! recomputed from the current residue whenever damage is reported, so the
//! residue never counts twice.

use serde::{Deserialize, Serialize};

use super::cycle::{Cycle, CycleSink, RollbackSink};
use super::damage_model::DamageModel;
use super::error::FatigueError;

/// Running damage sum of one hot spot.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DamageSum {
    pub damage: f64,
    pub cycles: f64,
}

/// A cycle sink that adds each cycle's damage to a [`DamageSum`]. The first
/// invalid cycle (mean stress at or above the ultimate strength) is kept and
/// reported by [`Miner::finish`].
pub struct Miner<'a> {
    model: &'a DamageModel,
    sum: DamageSum,
    error: Option<FatigueError>,
}

impl<'a> Miner<'a> {
    pub fn new(model: &'a DamageModel, start: DamageSum) -> Self {
        Miner {
            model,
            sum: start,
            error: None,
        }
    }

    /// The sum, or the first error met.
    pub fn finish(self) -> Result<DamageSum, FatigueError> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.sum),
        }
    }
}

impl CycleSink for Miner<'_> {
    fn cycle(&mut self, cycle: &Cycle) {
        match self.model.damage(cycle) {
            Ok(d) => {
                self.sum.damage += d;
                self.sum.cycles += cycle.count;
            }
            Err(e) => {
                self.error.get_or_insert(e);
            }
        }
    }
}

/// The checkpoint is the sum and whether an error had been met.
impl RollbackSink for Miner<'_> {
    type Checkpoint = (DamageSum, bool);

    fn checkpoint(&self) -> (DamageSum, bool) {
        (self.sum, self.error.is_some())
    }

    fn roll_back(&mut self, (sum, had_error): (DamageSum, bool)) {
        self.sum = sum;
        if !had_error {
            self.error = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::{RainflowCounter, catalogue};

    /// Palmgren-Miner at constant amplitude: D = n / N, with N = 2e6 (90/S)^3
    /// on EN 1993-1-9 category 90 (S = 120 MPa >= Delta sigma_D). The history
    /// 0, S, 0, ... of n cycles is counted from raw samples: closed plus
    /// residue damage is n / N (relative 1e-12).
    #[test]
    fn constant_amplitude_miner_is_n_over_n() {
        let model = DamageModel::plain(catalogue::curve("en1993:90").unwrap());
        let n = 1000;
        let s = 120.0;
        let samples: Vec<f64> = (0..=2 * n).map(|i| if i % 2 == 0 { 0.0 } else { s }).collect();
        let mut counter = RainflowCounter::new(0.0).unwrap();
        let mut closed = Miner::new(&model, DamageSum::default());
        for chunk in samples.chunks(77) {
            counter.feed(chunk, &mut closed).unwrap();
        }
        let closed = closed.finish().unwrap();
        let mut residue = Miner::new(&model, DamageSum::default());
        counter.residue_cycles(&mut residue);
        let residue = residue.finish().unwrap();
        let big_n = 2e6 * (90.0f64 / s).powi(3);
        let total = closed.damage + residue.damage;
        assert!((total / (n as f64 / big_n) - 1.0).abs() < 1e-12);
        assert_eq!(closed.cycles + residue.cycles, n as f64);
        assert!(residue.damage > 0.0 && residue.damage < closed.damage);
    }

    /// Below the cut-off (EN 1993-1-9 Delta sigma_L = 36.4 MPa for 90) no damage.
    #[test]
    fn no_damage_below_cutoff() {
        let model = DamageModel::plain(catalogue::curve("en1993:90").unwrap());
        let mut miner = Miner::new(&model, DamageSum::default());
        miner.cycle(&Cycle {
            range: 30.0,
            mean: 0.0,
            count: 1.0,
            start: 0,
            end: 1,
        });
        assert_eq!(miner.finish().unwrap().damage, 0.0);
    }
}
