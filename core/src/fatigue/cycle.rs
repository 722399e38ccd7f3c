//! Reversals, counted cycles and the sink that receives them.

use serde::{Deserialize, Serialize};

/// A peak or valley of the load history: its value and its global 0-based
/// sample index in the whole history (across all chunks).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Reversal {
    pub value: f64,
    pub index: u64,
}

/// One counted rainflow cycle (ASTM E1049-85): a full cycle (`count` 1.0) or a
/// half cycle (`count` 0.5) between the reversals at sample indices `start`
/// and `end` (`start < end`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    pub range: f64,
    pub mean: f64,
    pub count: f64,
    pub start: u64,
    pub end: u64,
}

impl Cycle {
    /// The cycle between two reversals, `first` earlier in the history.
    #[inline(always)]
    pub fn between(first: Reversal, second: Reversal, count: f64) -> Self {
        Cycle {
            range: (second.value - first.value).abs(),
            mean: 0.5 * (first.value + second.value),
            count,
            start: first.index,
            end: second.index,
        }
    }

    /// Largest value of the cycle.
    pub fn max(&self) -> f64 {
        self.mean + 0.5 * self.range
    }

    /// Smallest value of the cycle.
    pub fn min(&self) -> f64 {
        self.mean - 0.5 * self.range
    }
}

/// Receives cycles in counting order. Histograms, matrices and damage
/// accumulators are sinks; so is any `FnMut(&Cycle)` and `Vec<Cycle>`.
pub trait CycleSink {
    fn cycle(&mut self, cycle: &Cycle);
}

impl<F: FnMut(&Cycle)> CycleSink for F {
    #[inline(always)]
    fn cycle(&mut self, cycle: &Cycle) {
        self(cycle)
    }
}

impl CycleSink for Vec<Cycle> {
    #[inline(always)]
    fn cycle(&mut self, cycle: &Cycle) {
        self.push(*cycle)
    }
}

/// A sink that can take back every cycle it received after a checkpoint.
/// [`super::RainflowCounter::feed_transactional`] needs it to check the
/// samples block by block while counting (one pass over the chunk) and still
/// undo a chunk that turns out to hold a non-finite sample. Sums and lists
/// are cheap to mark: a copy of the sums, the length of the list.
pub trait RollbackSink: CycleSink {
    type Checkpoint;
    /// Marks what the sink holds now.
    fn checkpoint(&self) -> Self::Checkpoint;
    /// Forgets every cycle received since `to` was taken.
    fn roll_back(&mut self, to: Self::Checkpoint);
}

impl RollbackSink for Vec<Cycle> {
    type Checkpoint = usize;

    fn checkpoint(&self) -> usize {
        self.len()
    }

    fn roll_back(&mut self, to: usize) {
        self.truncate(to);
    }
}
