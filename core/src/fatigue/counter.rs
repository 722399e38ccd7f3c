//! The streaming rainflow counter: raw samples in, ASTM E1049-85 cycles out.
//!
//! Feeding a history chunk by chunk gives exactly the cycles (values, counting
//! order and global sample indices) of counting it at once. The state
//! ([`RainflowState`]: the reversal detector and the stack of unmatched
//! reversals) serializes with serde, so counting can stop after one duty cycle
//! and resume months later.
//!
//! Cycles closed by confirmed reversals are final and go to the sink of
//! [`RainflowCounter::feed`]. The residue (unmatched reversals plus the last
//! extreme reached) is only final when the history ends: [`RainflowCounter::residue_cycles`]
//! counts it as ASTM counts the end of a history without changing the state,
//! so its damage can be reported at any time and is never counted twice.

use serde::{Deserialize, Serialize};

use super::buffered_stack::{CycleBuffer, WorkStack};
use super::cycle::{CycleSink, Reversal, RollbackSink};
use super::error::{FatigueError, non_negative};
pub use super::finite::first_non_finite;
use super::rainflow::{count_residue, push_reversal};
use super::reversals::ReversalDetector;
use super::word_count::count_words;
use super::word_steps::WordKernel;

/// Samples processed per block: the reversal buffer stays in L1 cache.
const BLOCK: usize = 2048;

/// Everything needed to resume counting a history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RainflowState {
    pub detector: ReversalDetector,
    /// Confirmed reversals not yet matched into cycles, oldest first.
    pub stack: Vec<Reversal>,
}

impl RainflowState {
    /// Checks what counting relies on: a valid gate and direction, a pending
    /// extreme exactly when the direction is known, finite values, and
    /// reversal indices increasing and below the samples seen.
    pub fn validate(&self) -> Result<(), FatigueError> {
        let bad = |what: &str| Err(FatigueError::InvalidState(what.to_string()));
        let d = &self.detector;
        if !(d.hysteresis.is_finite() && d.hysteresis >= 0.0) {
            return bad("hysteresis must be finite and >= 0");
        }
        if !(-1..=1).contains(&d.direction) || (d.direction == 0) != d.pending.is_none() {
            return bad("direction and pending extreme disagree");
        }
        if d.start.is_none() != (d.samples_seen == 0) || (d.start.is_none() && !self.stack.is_empty()) {
            return bad("starting point and samples seen disagree");
        }
        let mut previous: Option<u64> = None;
        for r in self.stack.iter().chain(d.pending.iter()) {
            if !r.value.is_finite() || r.index >= d.samples_seen || previous.is_some_and(|p| r.index <= p) {
                return bad("reversals must be finite with increasing indices below the samples seen");
            }
            previous = Some(r.index);
        }
        Ok(())
    }
}

/// Streaming rainflow counter with a reused, allocation-free hot path.
#[derive(Debug, Clone)]
pub struct RainflowCounter {
    state: RainflowState,
    buffer: Vec<Reversal>,
    cycles: CycleBuffer,
    /// The stack while a chunk is counted (copied from and back to `state`).
    work: WorkStack,
    /// The word kernel of the ungated extraction (not part of the state:
    /// every kernel gives the same reversals).
    kernel: WordKernel,
}

impl RainflowCounter {
    /// A counter at the start of a history; `hysteresis` >= 0 (0 = no gate).
    pub fn new(hysteresis: f64) -> Result<Self, FatigueError> {
        non_negative("hysteresis", hysteresis)?;
        Self::from_state(RainflowState {
            detector: ReversalDetector::new(hysteresis),
            stack: Vec::with_capacity(64),
        })
    }

    /// Resumes from a saved state, checked for consistency (it may come from a file).
    pub fn from_state(state: RainflowState) -> Result<Self, FatigueError> {
        state.validate()?;
        Ok(RainflowCounter {
            state,
            buffer: vec![Reversal::default(); BLOCK + 1],
            cycles: CycleBuffer::default(),
            work: WorkStack::default(),
            kernel: WordKernel::detect(),
        })
    }

    /// The same counter with the word masks built by `kernel` (by default
    /// the fastest this CPU runs); the cycles and the state are the same with
    /// every kernel, which the tests check and the benchmarks compare.
    pub fn with_word_kernel(mut self, kernel: WordKernel) -> Self {
        self.kernel = kernel;
        self
    }

    /// Goes back to a state this counter held before.
    pub(crate) fn rewind(&mut self, state: RainflowState) {
        self.state = state;
    }

    /// The state to save.
    pub fn state(&self) -> &RainflowState {
        &self.state
    }

    /// Samples consumed so far.
    pub fn samples_seen(&self) -> u64 {
        self.state.detector.samples_seen
    }

    /// Counts the next chunk of the history; closed cycles go to `sink` in
    /// counting order. A non-finite sample is an error that leaves the state
    /// untouched and sends nothing to `sink`: the whole chunk is checked
    /// before any of it is counted, since a cycle handed to an arbitrary sink
    /// cannot be taken back. [`Self::feed_transactional`] keeps the same
    /// promise in one pass over the chunk for sinks that can roll back.
    pub fn feed<S: CycleSink + ?Sized>(&mut self, samples: &[f64], sink: &mut S) -> Result<(), FatigueError> {
        if let Some(k) = first_non_finite(samples) {
            return Err(self.non_finite(samples, k));
        }
        self.work.load(&self.state.stack);
        let mut done = 0;
        while done < samples.len() {
            let rest = &samples[done..];
            if self.counts_from_words() {
                let counted = self.count_from_words::<_, false>(rest, sink);
                debug_assert!(counted.is_ok(), "the chunk was checked");
                break;
            }
            let block = &rest[..rest.len().min(BLOCK)];
            self.count_block(block, sink);
            done += block.len();
        }
        self.work.store(&mut self.state.stack);
        Ok(())
    }

    /// [`Self::feed`] with the same cycles and the same promise: a
    /// non-finite sample is an error that leaves the state untouched and
    /// leaves `sink` as it was before the call. The samples are checked as
    /// they are counted (word by word without a gate, block by block with
    /// one), so the chunk is read from memory once; a non-finite sample
    /// found after cycles went out rolls `sink` back to its checkpoint and
    /// the detector back to its saved copy (the stack is only written back
    /// to the state at the end).
    pub fn feed_transactional<S: RollbackSink + ?Sized>(
        &mut self,
        samples: &[f64],
        sink: &mut S,
    ) -> Result<(), FatigueError> {
        let checkpoint = sink.checkpoint();
        let detector = self.state.detector.clone();
        self.work.load(&self.state.stack);
        let mut done = 0;
        while done < samples.len() {
            let rest = &samples[done..];
            let counted = if self.counts_from_words() {
                self.count_from_words::<_, true>(rest, sink).map(|()| rest.len())
            } else {
                let block = &rest[..rest.len().min(BLOCK)];
                self.state
                    .detector
                    .extract_checked_with(self.kernel, block, &mut self.buffer)
                    .map(|n| {
                        self.work.push(&self.buffer[..n], sink, &mut self.cycles);
                        block.len()
                    })
            };
            match counted {
                Ok(len) => done += len,
                Err(k) => {
                    self.state.detector = detector;
                    sink.roll_back(checkpoint);
                    return Err(self.non_finite(samples, done + k));
                }
            }
        }
        self.work.store(&mut self.state.stack);
        Ok(())
    }

    /// The rest of a chunk counted straight from the word masks
    /// ([`count_words`]; `Err(k)`: `rest[k]` is not finite, when `CHECKED`).
    #[inline(always)]
    fn count_from_words<S: CycleSink + ?Sized, const CHECKED: bool>(
        &mut self,
        rest: &[f64],
        sink: &mut S,
    ) -> Result<(), usize> {
        count_words::<_, CHECKED>(
            self.kernel,
            &mut self.state.detector,
            &mut self.work,
            &mut self.cycles,
            rest,
            sink,
        )
    }

    /// Whether the rest of a chunk can be counted straight from the word
    /// masks ([`count_words`]): no gate, the direction known and two
    /// reversals on the stack (true after the first few reversals).
    fn counts_from_words(&self) -> bool {
        let detector = &self.state.detector;
        detector.hysteresis == 0.0 && detector.direction != 0 && self.work.len() >= 2
    }

    /// One block of finite samples: its reversals onto the work stack.
    #[inline(always)]
    fn count_block<S: CycleSink + ?Sized>(&mut self, block: &[f64], sink: &mut S) {
        let n = self.state.detector.extract_with(self.kernel, block, &mut self.buffer);
        self.work.push(&self.buffer[..n], sink, &mut self.cycles);
    }

    /// The error for the non-finite sample `samples[k]` of the chunk being fed.
    fn non_finite(&self, samples: &[f64], k: usize) -> FatigueError {
        FatigueError::NonFiniteSample {
            index: self.samples_seen() + k as u64,
            value: samples[k],
        }
    }

    /// The open reversals: unmatched reversals and the last extreme reached
    /// (what the state carries into the next chunk).
    pub fn open_reversals(&self) -> Vec<Reversal> {
        let mut open = self.state.stack.clone();
        open.extend(self.state.detector.pending());
        open
    }

    /// Counts what the history would add if it ended now: the last extreme
    /// pushed as a reversal (it may close cycles) and then every range left as
    /// a half cycle. Returns that residue (ASTM E1049-85's residue at the end
    /// of the history). The state is not changed.
    pub fn residue_cycles<S: CycleSink + ?Sized>(&self, sink: &mut S) -> Vec<Reversal> {
        let mut stack = self.state.stack.clone();
        if let Some(last) = self.state.detector.pending() {
            push_reversal(&mut stack, last, sink);
        }
        count_residue(&stack, sink);
        stack
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::cycle::Cycle;
    use crate::fatigue::extract_reversals;
    use proptest::prelude::*;

    /// Whole-history count: every cycle, closed and residue, in ASTM order.
    fn count_whole(samples: &[f64], hysteresis: f64) -> Vec<Cycle> {
        let mut counter = RainflowCounter::new(hysteresis).unwrap();
        let mut cycles = Vec::new();
        counter.feed(samples, &mut cycles).unwrap();
        counter.residue_cycles(&mut cycles);
        cycles
    }

    /// Chunked count with the state saved to JSON and restored between chunks.
    fn count_chunked(samples: &[f64], hysteresis: f64, sizes: &[usize]) -> Vec<Cycle> {
        count_with_kernel(samples, hysteresis, sizes, WordKernel::detect(), false)
    }

    fn range_count_mean(cycles: &[Cycle]) -> Vec<(f64, f64, f64)> {
        cycles.iter().map(|c| (c.range, c.count, c.mean)).collect()
    }

    /// ASTM E1049-85 Table 4 from raw samples with plateaus and non-reversal
    /// points, fed one sample at a time: the same counts, and the start/end
    /// indices point at the raw samples of the reversals.
    #[test]
    fn astm_example_from_raw_samples_one_sample_chunks() {
        let raw = [
            -2.0, -2.0, 0.0, 1.0, -3.0, 5.0, 5.0, 2.0, -1.0, 3.0, -4.0, 0.0, 4.0, -2.0, -2.0,
        ];
        let cycles = count_chunked(&raw, 0.0, &[1]);
        let got: Vec<(f64, f64, u64, u64)> = cycles.iter().map(|c| (c.range, c.count, c.start, c.end)).collect();
        assert_eq!(
            got,
            vec![
                (3.0, 0.5, 0, 3),
                (4.0, 0.5, 3, 4),
                (4.0, 1.0, 8, 9),
                (8.0, 0.5, 4, 5),
                (9.0, 0.5, 5, 10),
                (8.0, 0.5, 10, 12),
                (6.0, 0.5, 12, 13),
            ]
        );
    }

    /// A NaN is rejected with its global index and the state is unchanged.
    #[test]
    fn non_finite_sample_is_rejected_without_side_effects() {
        let mut counter = RainflowCounter::new(0.0).unwrap();
        let mut cycles = Vec::new();
        counter.feed(&[0.0, 2.0, 1.0], &mut cycles).unwrap();
        let before = counter.state().clone();
        let err = counter.feed(&[3.0, f64::NAN], &mut cycles).unwrap_err();
        assert!(matches!(err, FatigueError::NonFiniteSample { index: 4, .. }));
        assert_eq!(counter.state(), &before);
    }

    /// The one-pass feed finds a NaN or an infinity blocks after the first
    /// (inside a 64-sample word, at a block start, as the last sample; with
    /// and without a gate): the error names its global index, the state is
    /// unchanged and the sink holds exactly what it held before the call,
    /// though cycles of the earlier blocks had reached it.
    #[test]
    fn non_finite_sample_in_a_later_block_is_rolled_back() {
        let walk: Vec<f64> = (0..5 * BLOCK).map(|i| ((i * 7919) % 101) as f64).collect();
        let rest = walk.len() - (BLOCK + 3);
        for (bad, gate, at) in [
            (f64::NAN, 0.0, 2 * BLOCK + 17),
            (f64::INFINITY, 0.0, rest - 1),
            (f64::NEG_INFINITY, 0.0, 3 * BLOCK),
            (f64::NAN, 0.5, 2 * BLOCK + 17),
            (f64::INFINITY, 0.5, rest - 1),
        ] {
            let mut counter = RainflowCounter::new(gate).unwrap();
            let mut cycles = Vec::new();
            counter.feed_transactional(&walk[..BLOCK + 3], &mut cycles).unwrap();
            let (before, kept) = (counter.state().clone(), cycles.clone());
            let mut chunk = walk[BLOCK + 3..].to_vec();
            chunk[at] = bad;
            let mut probe = cycles.clone();
            counter.feed(&chunk[..at], &mut probe).unwrap();
            assert!(probe.len() > kept.len() + 100, "earlier blocks close cycles");
            counter = RainflowCounter::from_state(before.clone()).unwrap();
            let err = counter.feed_transactional(&chunk, &mut cycles).unwrap_err();
            let index = (BLOCK + 3 + at) as u64;
            assert!(matches!(err, FatigueError::NonFiniteSample { index: i, .. } if i == index));
            assert_eq!(counter.state(), &before);
            assert_eq!(cycles, kept);
        }
    }

    /// Residue damage must not count twice: reporting the residue leaves the
    /// state as it was, so the next chunk continues exactly.
    #[test]
    fn residue_report_does_not_change_state() {
        let mut counter = RainflowCounter::new(0.0).unwrap();
        counter.feed(&[0.0, 5.0, 1.0, 4.0], &mut Vec::new()).unwrap();
        let before = counter.state().clone();
        let mut residue = Vec::new();
        counter.residue_cycles(&mut residue);
        assert_eq!(counter.state(), &before);
        assert_eq!(residue.iter().map(|c| c.count).sum::<f64>(), 1.5);
    }

    /// Integer-valued samples keep every difference, midpoint and offset exact.
    fn signal() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(-50i32..50, 1..300).prop_map(|v| v.into_iter().map(f64::from).collect())
    }

    /// Four-point rainflow (Amzallag et al. 1994): an inner range no larger
    /// than both its neighbours is a full cycle; what is left counts as half
    /// cycles. McInnes and Meehan (2008) show its cycles equal those of the
    /// ASTM three-point method; written independently of the stack code.
    fn four_point_reference(samples: &[f64]) -> Vec<(f64, f64, f64)> {
        let mut rest: Vec<f64> = Vec::new();
        let mut cycles = Vec::new();
        for r in extract_reversals(samples, 0.0) {
            rest.push(r.value);
            while rest.len() >= 4 {
                let n = rest.len();
                let (a, b, c, d) = (rest[n - 4], rest[n - 3], rest[n - 2], rest[n - 1]);
                let inner = (c - b).abs();
                if inner <= (b - a).abs() && inner <= (d - c).abs() {
                    cycles.push((inner, 0.5 * (b + c), 1.0));
                    rest.drain(n - 3..n - 1);
                } else {
                    break;
                }
            }
        }
        for w in rest.windows(2) {
            cycles.push(((w[1] - w[0]).abs(), 0.5 * (w[0] + w[1]), 0.5));
        }
        cycles
    }

    fn sorted(mut v: Vec<(f64, f64, f64)>) -> Vec<(f64, f64, f64)> {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    }

    /// Reversals of a whole history written plainly from ASTM E1049-85
    /// section 3.1.5 with the gate of the module doc: the first sample, then
    /// each extreme (a plateau's first sample) once the signal has moved back
    /// from it by more than `gate`, and the last extreme reached.
    fn plain_reversals(samples: &[f64], gate: f64) -> Vec<Reversal> {
        let mut reversals = vec![Reversal {
            value: samples[0],
            index: 0,
        }];
        let mut extreme: Option<(Reversal, f64)> = None;
        for (k, &x) in samples.iter().enumerate().skip(1) {
            let here = Reversal {
                value: x,
                index: k as u64,
            };
            match extreme {
                None => {
                    if (x - samples[0]).abs() > gate {
                        extreme = Some((here, (x - samples[0]).signum()));
                    }
                }
                Some((e, direction)) => {
                    if (x - e.value) * direction > 0.0 {
                        extreme = Some((here, direction));
                    } else if (e.value - x) * direction > gate {
                        reversals.push(e);
                        extreme = Some((here, -direction));
                    }
                }
            }
        }
        reversals.extend(extreme.map(|(e, _)| e));
        reversals
    }

    /// The ASTM E1049-85 three-point rainflow count (section 5.4.4) written
    /// plainly: push each reversal; while X (the latest range) >= Y (the one
    /// before), count Y as a half cycle if it holds the starting point (the
    /// stack bottom, which then moves on) or else as one cycle whose two
    /// reversals leave; at the end every range left counts as a half cycle.
    fn plain_astm_three_point(samples: &[f64], gate: f64) -> Vec<Cycle> {
        let mut stack: Vec<Reversal> = Vec::new();
        let mut cycles = Vec::new();
        for r in plain_reversals(samples, gate) {
            stack.push(r);
            while stack.len() >= 3 {
                let n = stack.len();
                let x = (stack[n - 1].value - stack[n - 2].value).abs();
                let y = (stack[n - 2].value - stack[n - 3].value).abs();
                if x < y {
                    break;
                }
                if n == 3 {
                    cycles.push(Cycle::between(stack[0], stack[1], 0.5));
                    stack.remove(0);
                } else {
                    cycles.push(Cycle::between(stack[n - 3], stack[n - 2], 1.0));
                    stack.drain(n - 3..n - 1);
                }
            }
        }
        for pair in stack.windows(2) {
            cycles.push(Cycle::between(pair[0], pair[1], 0.5));
        }
        cycles
    }

    /// An integer random walk longer than a processing block (steps -3..=3,
    /// a zero step is a plateau), so chunks and blocks end anywhere.
    fn long_walk() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(-3i32..=3, 1..6000).prop_map(|steps| {
            let mut level = 0i32;
            steps
                .into_iter()
                .map(|step| {
                    level += step;
                    f64::from(level)
                })
                .collect()
        })
    }

    /// Alternating peaks and valleys whose amplitude grows for a while (each
    /// reversal closes the range holding the starting point: half cycles)
    /// and then shrinks (the stack grows deep), then one large swing that
    /// closes the deep stack in one cascade; every sample is a reversal, so
    /// the words walk 63 or 64 set bits.
    fn funnels() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec((1usize..300, 1usize..600, 1i32..4), 1..4).prop_map(|funnels| {
            let mut samples = Vec::new();
            for (growing, shrinking, step) in funnels {
                let amplitudes = (1..=growing).chain((1..=shrinking).rev());
                for (k, a) in amplitudes.enumerate() {
                    let a = f64::from(step) * a as f64;
                    samples.push(if k % 2 == 0 { a } else { -a });
                }
                let last = samples.last().copied().unwrap_or(0.0);
                samples.push(if last > 0.0 { -1e4 } else { 1e4 });
            }
            samples
        })
    }

    /// A whole-history count with the given word kernel, through `feed` or
    /// `feed_transactional`, in chunks of `sizes` (cycled), the state saved
    /// to JSON and restored between chunks.
    fn count_with_kernel(
        samples: &[f64],
        hysteresis: f64,
        sizes: &[usize],
        kernel: WordKernel,
        transactional: bool,
    ) -> Vec<Cycle> {
        let mut counter = RainflowCounter::new(hysteresis).unwrap().with_word_kernel(kernel);
        let mut cycles = Vec::new();
        let mut rest = samples;
        for &size in sizes.iter().cycle() {
            if rest.is_empty() {
                break;
            }
            let (chunk, next) = rest.split_at(size.min(rest.len()));
            if transactional {
                counter.feed_transactional(chunk, &mut cycles).unwrap();
            } else {
                counter.feed(chunk, &mut cycles).unwrap();
            }
            rest = next;
            let saved = serde_json::to_string(counter.state()).unwrap();
            counter = RainflowCounter::from_state(serde_json::from_str(&saved).unwrap())
                .unwrap()
                .with_word_kernel(kernel);
        }
        counter.residue_cycles(&mut cycles);
        cycles
    }

    /// Integer-valued levels held for 1 to 4 samples: many plateaus, also at
    /// the start and end of the history.
    fn signal_with_plateaus() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec((-30i32..30, 1usize..5), 1..200).prop_map(|levels| {
            levels
                .into_iter()
                .flat_map(|(level, hold)| std::iter::repeat_n(f64::from(level), hold))
                .collect()
        })
    }

    /// A walk of non-zero integer steps with a rare repeated sample: most
    /// 64-sample words have no plateau (the bit-mask path of the extraction),
    /// some do, and turns fall on every bit position of a word.
    fn walk_with_rare_plateaus() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec((1i32..=4, any::<bool>(), 0u8..200), 1..1500).prop_map(|steps| {
            let mut level = 0i32;
            steps
                .into_iter()
                .map(|(size, up, hold)| {
                    if hold != 0 {
                        level += if up { size } else { -size };
                    }
                    f64::from(level)
                })
                .collect()
        })
    }

    /// A tampered state is refused instead of counting nonsense.
    #[test]
    fn inconsistent_state_is_rejected() {
        let mut counter = RainflowCounter::new(0.0).unwrap();
        counter.feed(&[0.0, 3.0, 1.0, 4.0], &mut Vec::new()).unwrap();
        let mut state = counter.state().clone();
        state.detector.pending = None;
        assert!(matches!(
            RainflowCounter::from_state(state),
            Err(FatigueError::InvalidState(_))
        ));
        let mut state = counter.state().clone();
        state.stack.reverse();
        assert!(RainflowCounter::from_state(state).is_err());
        assert!(RainflowCounter::from_state(counter.state().clone()).is_ok());
    }

    /// The state survives JSON with arbitrary (non-integer) values bit for bit.
    #[test]
    fn state_round_trips_through_json_exactly() {
        let samples: Vec<f64> = (0..500)
            .map(|i| (f64::from(i) * 0.731).sin() * 123.456_789 + 1e-3 * f64::from(i))
            .collect();
        let mut counter = RainflowCounter::new(0.0).unwrap();
        counter.feed(&samples, &mut Vec::new()).unwrap();
        let restored: RainflowState = serde_json::from_str(&serde_json::to_string(counter.state()).unwrap()).unwrap();
        assert_eq!(&restored, counter.state());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Streaming (DESIGN.md, Fatigue): any chunking, with the state saved
        /// and restored between chunks, equals counting the whole at once,
        /// indices included.
        #[test]
        fn any_chunking_equals_whole(samples in signal(), sizes in prop::collection::vec(1usize..40, 1..8),
                                     gate in prop::sample::select(vec![0.0, 0.5, 3.0])) {
            prop_assert_eq!(count_chunked(&samples, gate, &sizes), count_whole(&samples, gate));
        }

        /// ASTM E1049-85: total count = (number of reversals - 1) / 2.
        #[test]
        fn total_count_is_half_of_reversals_minus_one(samples in signal()) {
            let reversals = extract_reversals(&samples, 0.0).len() as f64;
            let total: f64 = count_whole(&samples, 0.0).iter().map(|c| c.count).sum();
            prop_assert_eq!(total, (reversals - 1.0) / 2.0);
        }

        /// The largest rainflow range is max - min of the history.
        #[test]
        fn largest_range_is_max_minus_min(samples in signal()) {
            let max = samples.iter().cloned().fold(f64::MIN, f64::max);
            let min = samples.iter().cloned().fold(f64::MAX, f64::min);
            let largest = count_whole(&samples, 0.0).iter().map(|c| c.range).fold(0.0, f64::max);
            prop_assert_eq!(largest, max - min);
        }

        /// Samples between neighbours (midpoints) and repeated samples are not
        /// reversals: ranges, counts and means are unchanged.
        #[test]
        fn non_reversal_samples_change_nothing(samples in signal(), seed in any::<u64>()) {
            let mut padded = Vec::new();
            let mut bits = seed;
            for w in samples.windows(2) {
                padded.push(w[0]);
                bits = bits.rotate_left(7) ^ 0x9e37_79b9_7f4a_7c15;
                match bits % 3 {
                    0 => padded.push(0.5 * (w[0] + w[1])),
                    1 => padded.push(w[0]),
                    _ => {}
                }
            }
            padded.push(*samples.last().unwrap());
            prop_assert_eq!(range_count_mean(&count_whole(&padded, 0.0)), range_count_mean(&count_whole(&samples, 0.0)));
        }

        /// A constant offset shifts the means only.
        #[test]
        fn constant_offset_shifts_means_only(samples in signal(), offset in -1000i32..1000) {
            let offset = f64::from(offset);
            let shifted: Vec<f64> = samples.iter().map(|x| x + offset).collect();
            let a = count_whole(&samples, 0.0);
            let b = count_whole(&shifted, 0.0);
            prop_assert_eq!(a.len(), b.len());
            for (a, b) in a.iter().zip(&b) {
                prop_assert_eq!((a.range, a.count, a.start, a.end, a.mean + offset), (b.range, b.count, b.start, b.end, b.mean));
            }
        }

        /// Scaling by a power of two (exact in floating point) scales ranges and means.
        #[test]
        fn scaling_scales_ranges(samples in signal(), power in -8i32..8) {
            let scale = 2f64.powi(power);
            let scaled: Vec<f64> = samples.iter().map(|x| x * scale).collect();
            let a = count_whole(&samples, 0.0);
            let b = count_whole(&scaled, 0.0);
            prop_assert_eq!(a.len(), b.len());
            for (a, b) in a.iter().zip(&b) {
                prop_assert_eq!((a.range * scale, a.mean * scale, a.count, a.start, a.end), (b.range, b.mean, b.count, b.start, b.end));
            }
        }

        /// Three-point streaming counting and the independent four-point
        /// reference give the same cycles (as a multiset).
        #[test]
        fn three_point_equals_four_point_reference(samples in signal()) {
            let three = sorted(count_whole(&samples, 0.0).iter().map(|c| (c.range, c.mean, c.count)).collect());
            let four = sorted(four_point_reference(&samples));
            // Compare total counts per (range, mean): half-cycle pairs may pair up differently.
            let merge = |v: Vec<(f64, f64, f64)>| {
                let mut out: Vec<(f64, f64, f64)> = Vec::new();
                for (r, m, c) in v {
                    match out.last_mut() {
                        Some(last) if last.0 == r && last.1 == m => last.2 += c,
                        _ => out.push((r, m, c)),
                    }
                }
                out
            };
            prop_assert_eq!(merge(three), merge(four));
        }

        /// The streaming counter (block reversal extraction and block stack
        /// reduction), fed in random chunks with the state saved and restored
        /// between them, gives exactly the cycles of the plain ASTM E1049-85
        /// three-point count: values, counting order and sample indices.
        #[test]
        fn streaming_count_equals_plain_astm_three_point(samples in prop_oneof![signal(), signal_with_plateaus(), long_walk()],
                                                        sizes in prop::collection::vec(1usize..3000, 1..6),
                                                        gate in prop::sample::select(vec![0.0, 0.5, 2.0, 7.0])) {
            let expected = plain_astm_three_point(&samples, gate);
            prop_assert_eq!(count_chunked(&samples, gate, &sizes), expected.clone());
            prop_assert_eq!(count_whole(&samples, gate), expected);
        }

        /// The bit-mask word path of the ungated extraction, words with and
        /// without plateaus, cut into random chunks with the state saved and
        /// restored: exactly the cycles of the plain ASTM E1049-85 count.
        #[test]
        fn word_extraction_equals_plain_astm_three_point(samples in walk_with_rare_plateaus(),
                                                         sizes in prop::collection::vec(1usize..700, 1..6)) {
            let expected = plain_astm_three_point(&samples, 0.0);
            prop_assert_eq!(count_chunked(&samples, 0.0, &sizes), expected.clone());
            prop_assert_eq!(count_whole(&samples, 0.0), expected);
        }

        /// The one-pass feed (block checked, then counted) in random chunks,
        /// the state saved and restored between them, gives exactly the
        /// cycles of the plain ASTM E1049-85 three-point count.
        #[test]
        fn transactional_feed_equals_plain_astm_three_point(samples in prop_oneof![signal_with_plateaus(), long_walk()],
                                                          sizes in prop::collection::vec(1usize..5000, 1..6),
                                                          gate in prop::sample::select(vec![0.0, 0.5, 2.0])) {
            let expected = plain_astm_three_point(&samples, gate);
            let mut counter = RainflowCounter::new(gate).unwrap();
            let mut cycles = Vec::new();
            let mut rest = &samples[..];
            let mut k = 0;
            while !rest.is_empty() {
                let n = sizes[k % sizes.len()].min(rest.len());
                counter.feed_transactional(&rest[..n], &mut cycles).unwrap();
                rest = &rest[n..];
                k += 1;
                let saved = serde_json::to_string(counter.state()).unwrap();
                counter = RainflowCounter::from_state(serde_json::from_str(&saved).unwrap()).unwrap();
            }
            counter.residue_cycles(&mut cycles);
            prop_assert_eq!(cycles, expected);
        }

        /// Both word kernels (portable, and the detected one: AVX2 here), fed
        /// through `feed` and `feed_transactional` in random chunks with the
        /// state saved to JSON and restored between them: exactly the cycles
        /// of the plain ASTM E1049-85 three-point count, so the count straight
        /// from the word masks is exact with either kernel, over words with
        /// and without plateaus, deep stacks and cascades of half cycles.
        #[test]
        fn both_word_kernels_count_exactly(samples in prop_oneof![walk_with_rare_plateaus(), long_walk(), funnels()],
                                           sizes in prop::collection::vec(1usize..1500, 1..6)) {
            let expected = plain_astm_three_point(&samples, 0.0);
            for kernel in [WordKernel::Portable, WordKernel::detect()] {
                for transactional in [false, true] {
                    let got = count_with_kernel(&samples, 0.0, &sizes, kernel, transactional);
                    prop_assert_eq!(&got, &expected, "{:?}, transactional {}", kernel, transactional);
                }
            }
        }

        /// A NaN or an infinity anywhere in a chunk fed to
        /// `feed_transactional`, with either word kernel: the error names its
        /// global index, the state is unchanged and the sink holds exactly
        /// what it held before the call; counting then goes on as if the
        /// chunk had never been offered.
        #[test]
        fn both_word_kernels_roll_back_a_non_finite_chunk(samples in walk_with_rare_plateaus(),
                                                          split in any::<prop::sample::Index>(),
                                                          at in any::<prop::sample::Index>(),
                                                          bad in prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY])) {
            let split = split.index(samples.len());
            let (head, tail) = samples.split_at(split);
            prop_assume!(!tail.is_empty());
            let mut poisoned = tail.to_vec();
            let k = at.index(tail.len());
            poisoned[k] = bad;
            for kernel in [WordKernel::Portable, WordKernel::detect()] {
                let mut counter = RainflowCounter::new(0.0).unwrap().with_word_kernel(kernel);
                let mut cycles = Vec::new();
                counter.feed_transactional(head, &mut cycles).unwrap();
                let (state, held) = (counter.state().clone(), cycles.clone());
                let err = counter.feed_transactional(&poisoned, &mut cycles).unwrap_err();
                let index = (split + k) as u64;
                let named = match err {
                    FatigueError::NonFiniteSample { index, .. } => Some(index),
                    _ => None,
                };
                prop_assert_eq!(named, Some(index));
                prop_assert_eq!(counter.state(), &state);
                prop_assert_eq!(&cycles, &held);
                counter.feed_transactional(tail, &mut cycles).unwrap();
                counter.residue_cycles(&mut cycles);
                prop_assert_eq!(&cycles, &plain_astm_three_point(&samples, 0.0));
            }
        }

        /// With a hysteresis gate every counted range exceeds the gate.
        #[test]
        fn gated_ranges_exceed_gate(samples in signal(), gate in 0.5f64..20.0) {
            let cycles = count_whole(&samples, gate);
            prop_assert!(cycles.iter().all(|c| c.range > gate));
        }
    }
}
