//! One hot spot's fatigue over its whole life: the streaming counter and the
//! Miner sum of its closed cycles, saved and resumed duty cycle after duty
//! cycle. The residue's damage is recomputed from the saved residue at every
//! report and never enters the closed sum, so it is never counted twice.

use serde::{Deserialize, Serialize};

use super::counter::{RainflowCounter, RainflowState};
use super::cycle::{Cycle, CycleSink};
use super::damage_model::DamageModel;
use super::error::FatigueError;
use super::miner::{DamageSum, Miner};

/// What is stored between duty cycles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FatigueState {
    /// Name of the S-N curve the closed damage was computed with.
    pub curve: String,
    pub rainflow: RainflowState,
    /// Damage and count of the closed cycles so far.
    pub closed: DamageSum,
}

/// Damage at one moment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DamageReport {
    pub closed: DamageSum,
    /// The residue counted as if the history ended now.
    pub residue: DamageSum,
}

impl DamageReport {
    /// Closed plus residue damage.
    pub fn damage(&self) -> f64 {
        self.closed.damage + self.residue.damage
    }

    /// Closed plus residue cycle count.
    pub fn cycles(&self) -> f64 {
        self.closed.cycles + self.residue.cycles
    }
}

/// Streaming counter plus damage of one hot spot.
#[derive(Debug, Clone)]
pub struct FatigueAccumulator {
    model: DamageModel,
    counter: RainflowCounter,
    closed: DamageSum,
}

impl FatigueAccumulator {
    /// At the start of a life.
    pub fn new(model: DamageModel, hysteresis: f64) -> Result<Self, FatigueError> {
        Ok(FatigueAccumulator {
            model,
            counter: RainflowCounter::new(hysteresis)?,
            closed: DamageSum::default(),
        })
    }

    /// Resumes a saved life; the curve must be the one it was saved with.
    pub fn resume(model: DamageModel, state: FatigueState) -> Result<Self, FatigueError> {
        if state.curve != model.curve.name {
            return Err(FatigueError::InvalidCurve {
                curve: model.curve.name.clone(),
                reason: format!("the saved state was counted with curve {}", state.curve),
            });
        }
        Ok(FatigueAccumulator {
            model,
            counter: RainflowCounter::from_state(state.rainflow)?,
            closed: state.closed,
        })
    }

    /// Counts the next samples (MPa). On error nothing changes. The Miner
    /// sum is the counter's only sink, so the samples are checked while they
    /// are counted ([`RainflowCounter::feed_transactional`]).
    pub fn feed(&mut self, samples: &[f64]) -> Result<(), FatigueError> {
        let saved = self.counter.state().clone();
        let mut miner = Miner::new(&self.model, self.closed);
        let fed = self.counter.feed_transactional(samples, &mut miner);
        self.settle(saved, fed.and(miner.finish()))
    }

    /// [`Self::feed`], also handing every closed cycle to `observer`
    /// (a histogram, an equivalent-range sum).
    pub fn feed_observed<S: CycleSink + ?Sized>(
        &mut self,
        samples: &[f64],
        observer: &mut S,
    ) -> Result<(), FatigueError> {
        let saved = self.counter.state().clone();
        let mut miner = Miner::new(&self.model, self.closed);
        let fed = self.counter.feed(samples, &mut |c: &Cycle| {
            miner.cycle(c);
            observer.cycle(c);
        });
        self.settle(saved, fed.and(miner.finish()))
    }

    /// Keeps the new closed sum, or goes back to the counter state `saved`.
    fn settle(&mut self, saved: RainflowState, outcome: Result<DamageSum, FatigueError>) -> Result<(), FatigueError> {
        match outcome {
            Ok(closed) => {
                self.closed = closed;
                Ok(())
            }
            Err(e) => {
                self.counter.rewind(saved);
                Err(e)
            }
        }
    }

    /// Closed damage so far and the residue's damage now.
    pub fn report(&self) -> Result<DamageReport, FatigueError> {
        self.report_observed(&mut |_: &Cycle| {})
    }

    /// [`Self::report`], also handing the residue's cycles to `observer`.
    pub fn report_observed<S: CycleSink + ?Sized>(&self, observer: &mut S) -> Result<DamageReport, FatigueError> {
        let mut residue = Miner::new(&self.model, DamageSum::default());
        self.counter.residue_cycles(&mut |c: &Cycle| {
            residue.cycle(c);
            observer.cycle(c);
        });
        Ok(DamageReport {
            closed: self.closed,
            residue: residue.finish()?,
        })
    }

    /// The state to store.
    pub fn state(&self) -> FatigueState {
        FatigueState {
            curve: self.model.curve.name.clone(),
            rainflow: self.counter.state().clone(),
            closed: self.closed,
        }
    }

    pub fn counter(&self) -> &RainflowCounter {
        &self.counter
    }

    pub fn model(&self) -> &DamageModel {
        &self.model
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::catalogue;

    fn history() -> Vec<f64> {
        (0..3000)
            .map(|i| 80.0 * (f64::from(i) * 0.37).sin() + 45.0 * (f64::from(i) * 0.051).cos())
            .collect()
    }

    fn model() -> DamageModel {
        DamageModel::plain(catalogue::curve("en1993:71").unwrap())
    }

    /// A life counted in duty cycles, the state stored as JSON between them,
    /// reports bit for bit the damage of counting it at once; the residue
    /// damage of the intermediate reports never enters the closed sum.
    #[test]
    fn resumed_life_equals_whole_life_bitwise() {
        let samples = history();
        let mut whole = FatigueAccumulator::new(model(), 0.0).unwrap();
        whole.feed(&samples).unwrap();
        let expected = whole.report().unwrap();
        let mut stored: Option<String> = None;
        for duty_cycle in samples.chunks(701) {
            let mut acc = match &stored {
                None => FatigueAccumulator::new(model(), 0.0).unwrap(),
                Some(json) => FatigueAccumulator::resume(model(), serde_json::from_str(json).unwrap()).unwrap(),
            };
            acc.feed(duty_cycle).unwrap();
            let _ = acc.report().unwrap();
            stored = Some(serde_json::to_string(&acc.state()).unwrap());
        }
        let resumed = FatigueAccumulator::resume(model(), serde_json::from_str(&stored.unwrap()).unwrap()).unwrap();
        assert_eq!(resumed.report().unwrap(), expected);
        assert!(expected.residue.damage > 0.0 && expected.closed.damage > 0.0);
    }

    /// A cycle at a mean above the ultimate strength fails the feed (Goodman
    /// is undefined there) and leaves the accumulator as it was.
    #[test]
    fn failed_feed_changes_nothing() {
        let goodman = DamageModel::new(
            catalogue::curve("en1993:71").unwrap(),
            1.0,
            1.0,
            None,
            crate::fatigue::MeanStress::Goodman { ultimate: 300.0 },
        )
        .unwrap();
        let mut acc = FatigueAccumulator::new(goodman, 0.0).unwrap();
        acc.feed(&[0.0, 100.0, 0.0, 100.0]).unwrap();
        let before = acc.state();
        assert!(matches!(
            acc.feed(&[320.0, 310.0, 330.0, 0.0]),
            Err(FatigueError::MeanStressAboveUltimate { .. })
        ));
        assert_eq!(acc.state(), before);
    }

    /// A NaN late in a long duty cycle (blocks after cycles were counted
    /// into the Miner sum) fails the feed and leaves the accumulator as it was.
    #[test]
    fn late_non_finite_sample_changes_nothing() {
        let mut acc = FatigueAccumulator::new(model(), 0.0).unwrap();
        acc.feed(&history()[..500]).unwrap();
        let before = acc.state();
        let mut duty_cycle = history();
        duty_cycle[2900] = f64::NAN;
        assert!(matches!(
            acc.feed(&duty_cycle),
            Err(FatigueError::NonFiniteSample { index: 3400, .. })
        ));
        assert_eq!(acc.state(), before);
        acc.feed(&history()[..2900]).unwrap();
        assert!(acc.state().closed.damage > before.closed.damage);
    }

    #[test]
    fn resuming_with_another_curve_is_an_error() {
        let acc = FatigueAccumulator::new(model(), 0.0).unwrap();
        let other = DamageModel::plain(catalogue::curve("en1993:90").unwrap());
        assert!(FatigueAccumulator::resume(other, acc.state()).is_err());
    }
}
