//! Counting straight from the word masks (gate 0): each reversal the set-bit
//! walk of a 64-sample word finds ([`ReversalDetector::walk_word`]) is
//! pushed onto the stack at once ([`OpenRun::push`]), with no reversal
//! buffer written and read back in between. A word with a plateau (or a
//! non-finite sample, when checked) and the last partial word go through the
//! per-sample loop into a word-sized buffer first. The cycles go to the sink
//! after each run of [`RUN_WORDS`] words. Same reversals, cycles, order and
//! state as extracting the reversals first and pushing them.

#[cfg(target_arch = "x86_64")]
use pulp::NullaryFnOnce;

use super::buffered_stack::{CycleBuffer, OpenRun, WorkStack};
use super::cycle::{CycleSink, Reversal};
use super::finite::{all_finite, first_non_finite};
use super::reversals::{ReversalDetector, TakeReversal};
use super::word_steps::{PortableSteps, StepKernel, WORD, WordKernel};

/// Words per run of pushes whose cycles are delivered together (8 and 16
/// measured alike, 2 and 4 about 1 % slower).
const RUN_WORDS: usize = 8;

/// Counts `samples` onto `work`, cycles to `sink`. The detector must have no
/// gate and a known direction, and the stack at least two entries. With
/// `CHECKED`, `Err(k)` when `samples[k]` is the first non-finite sample;
/// then the detector and the stack are left part way (the caller restores
/// them) and cycles before it may have gone to the sink.
#[inline]
pub(crate) fn count_words<S: CycleSink + ?Sized, const CHECKED: bool>(
    kernel: WordKernel,
    detector: &mut ReversalDetector,
    work: &mut WorkStack,
    buffer: &mut CycleBuffer,
    samples: &[f64],
    sink: &mut S,
) -> Result<(), usize> {
    debug_assert!(detector.hysteresis == 0.0 && detector.direction != 0 && work.len() >= 2);
    let counting = WordCount {
        detector,
        work,
        buffer,
        samples,
        sink,
    };
    match kernel {
        WordKernel::Portable => counting.run::<_, CHECKED>(PortableSteps),
        #[cfg(target_arch = "x86_64")]
        WordKernel::Avx2(steps) => steps.0.vectorize(Avx2Count::<S, CHECKED> { counting, steps }),
    }
}

/// Everything one [`count_words`] call works on.
struct WordCount<'a, S: ?Sized> {
    detector: &'a mut ReversalDetector,
    work: &'a mut WorkStack,
    buffer: &'a mut CycleBuffer,
    samples: &'a [f64],
    sink: &'a mut S,
}

impl<S: CycleSink + ?Sized> WordCount<'_, S> {
    /// The words in runs of [`RUN_WORDS`], then the last partial word.
    #[inline(always)]
    fn run<K: StepKernel, const CHECKED: bool>(self, kernel: K) -> Result<(), usize> {
        let WordCount {
            detector,
            work,
            buffer,
            samples,
            sink,
        } = self;
        let (words, tail) = samples.as_chunks::<WORD>();
        let mut local = [Reversal::default(); WORD + 1];
        for (run, run_words) in words.chunks(RUN_WORDS).enumerate() {
            let mut open = work.open_run(RUN_WORDS * WORD, buffer);
            for (w, word) in run_words.iter().enumerate() {
                let masks = kernel.masks::<CHECKED>(word, detector.pending_value());
                if masks.irregular {
                    if CHECKED && !all_finite(word) {
                        let at = (run * RUN_WORDS + w) * WORD;
                        return Err(at + first_non_finite(word).unwrap_or(0));
                    }
                    let m = detector.extract_samples(word, &mut local);
                    push_all(&mut open, &local[..m]);
                } else {
                    detector.walk_word(word, masks.rising, &mut open);
                }
            }
            open.finish(sink);
        }
        if CHECKED && let Some(k) = first_non_finite(tail) {
            return Err(words.len() * WORD + k);
        }
        let mut open = work.open_run(WORD, buffer);
        let m = detector.extract_samples(tail, &mut local[..tail.len() + 1]);
        push_all(&mut open, &local[..m]);
        open.finish(sink);
        Ok(())
    }
}

impl TakeReversal for OpenRun<'_> {
    #[inline(always)]
    fn take(&mut self, reversal: Reversal) {
        self.push(reversal);
    }
}

/// Pushes reversals extracted into a buffer (a word with a plateau, the
/// last partial word).
#[inline(always)]
fn push_all(open: &mut OpenRun<'_>, reversals: &[Reversal]) {
    for &r in reversals {
        open.push(r);
    }
}

/// The word loop as an operation that [`pulp`] inlines whole into a function
/// compiled with AVX2 (see [`super::reversals`]).
#[cfg(target_arch = "x86_64")]
struct Avx2Count<'a, S: ?Sized, const CHECKED: bool> {
    counting: WordCount<'a, S>,
    steps: super::word_steps::Avx2Steps,
}

#[cfg(target_arch = "x86_64")]
impl<S: CycleSink + ?Sized, const CHECKED: bool> NullaryFnOnce for Avx2Count<'_, S, CHECKED> {
    type Output = Result<(), usize>;

    #[inline(always)]
    fn call(self) -> Result<(), usize> {
        self.counting.run::<_, CHECKED>(self.steps)
    }
}
