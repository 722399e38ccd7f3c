//! Streaming reversal (peak-valley) extraction from raw samples.
//!
//! ASTM E1049-85 counts ranges between reversals, the points where the
//! derivative of the load changes sign. The first sample of the history is a
//! reversal (the starting point S); so is the last extreme reached. Repeated
//! samples (plateaus) and samples on a monotone stretch are not reversals: a
//! plateau's reversal keeps the index of its first sample.
//!
//! The optional hysteresis gate `h >= 0` accepts a reversal only once the
//! signal has moved back from the extreme by more than `h`. Every range
//! between consecutive reversals, and hence every rainflow range, then
//! exceeds `h`; `h = 0` is plain reversal detection.
//!
//! Without a gate the samples are read in words of 64: a kernel
//! ([`super::word_steps`]: AVX2 where the CPU has it, else portable; chosen
//! once per call) builds the bit mask of the rising steps and flags a word
//! with a repeated (or, when checked, non-finite) sample. In a word without
//! a plateau a step that turns the direction confirms the sample before it,
//! so the reversals are the set bits of `rising ^ (rising << 1 | rising
//! before the word)`, emitted by walking the set bits (one loop exit per word
//! is the only branch that depends on the data). A word with a plateau, and
//! the last partial word, take the per-sample loop, which carries the
//! plateau's first index with mask blends. With a gate the running extreme,
//! its index and the direction are updated with selects. Either way a
//! candidate is written to the output buffer whose cursor advances only when
//! a reversal is confirmed.

#[cfg(target_arch = "x86_64")]
use pulp::NullaryFnOnce;
use serde::{Deserialize, Serialize};

use super::cycle::Reversal;
use super::finite::{all_finite, first_non_finite};
use super::word_steps::{PortableSteps, StepKernel, WORD, WordKernel};

/// Where the detector stands between two samples. Serializable: saving it
/// and resuming later continues the history exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReversalDetector {
    /// Hysteresis gate (same unit as the samples).
    pub hysteresis: f64,
    /// Samples consumed so far (the global index of the next sample).
    pub samples_seen: u64,
    /// The first sample of the history, `None` before any sample.
    pub start: Option<Reversal>,
    /// The running extreme: the last reversal candidate, not yet confirmed.
    /// `None` until the signal has left the starting value by more than the gate.
    pub pending: Option<Reversal>,
    /// +1 while rising towards `pending`, -1 while falling, 0 before that.
    pub direction: i8,
}

impl ReversalDetector {
    /// A detector at the start of a history.
    pub fn new(hysteresis: f64) -> Self {
        ReversalDetector {
            hysteresis,
            samples_seen: 0,
            start: None,
            pending: None,
            direction: 0,
        }
    }

    /// Consumes `samples` (all finite, checked by the caller), writes the
    /// confirmed reversals to `out[..n]` and returns `n`. `out` must hold at
    /// least `samples.len() + 1` entries.
    #[inline]
    pub fn extract(&mut self, samples: &[f64], out: &mut [Reversal]) -> usize {
        self.extract_with(WordKernel::detect(), samples, out)
    }

    /// [`Self::extract`] with the word masks built by `kernel` (the same
    /// reversals and state with every kernel).
    #[inline]
    pub fn extract_with(&mut self, kernel: WordKernel, samples: &[f64], out: &mut [Reversal]) -> usize {
        let mut n = 0;
        let mut rest = samples;
        if self.direction == 0 {
            let taken = self.find_direction(rest, out, &mut n);
            rest = &rest[taken..];
            if self.direction == 0 {
                return n;
            }
        }
        let out = &mut out[n..n + rest.len() + 1];
        let m = if self.hysteresis != 0.0 {
            self.extract_gated(rest, out)
        } else {
            match kernel {
                WordKernel::Portable => self.extract_ungated(PortableSteps, rest, out),
                #[cfg(target_arch = "x86_64")]
                WordKernel::Avx2(steps) => steps.0.vectorize(UngatedWords {
                    detector: self,
                    kernel: steps,
                    samples: rest,
                    out,
                }),
            }
        };
        n + m
    }

    /// [`Self::extract`] for samples not yet checked: `Err(k)` if
    /// `samples[k]` is the first non-finite sample, and then the detector is
    /// left part way through `samples` (the caller restores a saved copy).
    /// Without a gate each word is checked as it is read, so the samples
    /// come from memory once and in step with the counting.
    #[inline]
    pub fn extract_checked(&mut self, samples: &[f64], out: &mut [Reversal]) -> Result<usize, usize> {
        self.extract_checked_with(WordKernel::detect(), samples, out)
    }

    /// [`Self::extract_checked`] with the word masks built by `kernel` (the
    /// same reversals, state and error index with every kernel).
    #[inline]
    pub fn extract_checked_with(
        &mut self,
        kernel: WordKernel,
        samples: &[f64],
        out: &mut [Reversal],
    ) -> Result<usize, usize> {
        if self.hysteresis != 0.0 || self.direction == 0 {
            return match first_non_finite(samples) {
                Some(k) => Err(k),
                None => Ok(self.extract_with(kernel, samples, out)),
            };
        }
        match kernel {
            WordKernel::Portable => self.extract_ungated_checked(PortableSteps, samples, out),
            #[cfg(target_arch = "x86_64")]
            WordKernel::Avx2(steps) => steps.0.vectorize(CheckedWords {
                detector: self,
                kernel: steps,
                samples,
                out,
            }),
        }
    }

    /// Gate 0, samples checked word by word: a word flagged irregular is
    /// either not finite (the error) or has a plateau (the per-sample loop).
    #[inline(always)]
    fn extract_ungated_checked<K: StepKernel>(
        &mut self,
        kernel: K,
        samples: &[f64],
        out: &mut [Reversal],
    ) -> Result<usize, usize> {
        let (words, tail) = samples.as_chunks::<WORD>();
        let mut m = 0;
        for (w, word) in words.iter().enumerate() {
            let masks = kernel.masks::<true>(word, self.pending_value());
            let out = &mut out[m..m + WORD + 1];
            m += if masks.irregular {
                if !all_finite(word) {
                    return Err(w * WORD + first_non_finite(word).unwrap_or(0));
                }
                self.extract_samples(word, out)
            } else {
                self.extract_word(word, masks.rising, out)
            };
        }
        if let Some(k) = first_non_finite(tail) {
            return Err(words.len() * WORD + k);
        }
        Ok(m + self.extract_samples(tail, &mut out[m..m + tail.len() + 1]))
    }

    /// Gate 0: whole words through the bit masks (a word with a plateau per
    /// sample), the remainder per sample.
    #[inline(always)]
    fn extract_ungated<K: StepKernel>(&mut self, kernel: K, rest: &[f64], out: &mut [Reversal]) -> usize {
        let mut m = 0;
        let (words, tail) = rest.as_chunks::<WORD>();
        for word in words {
            let masks = kernel.masks::<false>(word, self.pending_value());
            let out = &mut out[m..m + WORD + 1];
            m += if masks.irregular {
                self.extract_samples(word, out)
            } else {
                self.extract_word(word, masks.rising, out)
            };
        }
        m + self.extract_samples(tail, &mut out[m..m + tail.len() + 1])
    }

    /// The value the next sample is compared with.
    #[inline(always)]
    pub(crate) fn pending_value(&self) -> f64 {
        self.pending.unwrap_or_default().value
    }

    /// One word of [`WORD`] samples without a plateau (gate 0) from its mask
    /// of rising steps. `out` holds `WORD + 1` entries.
    #[inline(always)]
    fn extract_word(&mut self, word: &[f64; WORD], rising_steps: u64, out: &mut [Reversal]) -> usize {
        let turns = self.turns(rising_steps);
        let base = self.samples_seen;
        out[0] = self.pending.unwrap_or_default();
        let mut m = (turns & 1) as usize;
        let mut rest = turns & !1;
        while rest != 0 {
            let j = rest.trailing_zeros() as usize;
            out[m] = Reversal {
                value: word[j - 1],
                index: base + j as u64 - 1,
            };
            m += 1;
            rest &= rest - 1;
        }
        self.end_word(word, rising_steps);
        m
    }

    /// [`Self::extract_word`] handing each reversal to `to` as the walk over
    /// the set bits finds it, in order, with no buffer in between.
    #[inline(always)]
    pub(crate) fn walk_word(&mut self, word: &[f64; WORD], rising_steps: u64, to: &mut impl TakeReversal) {
        let turns = self.turns(rising_steps);
        let base = self.samples_seen;
        if turns & 1 != 0 {
            to.take(self.pending.unwrap_or_default());
        }
        let mut rest = turns & !1;
        while rest != 0 {
            let j = rest.trailing_zeros() as usize;
            to.take(Reversal {
                value: word[(j - 1) % WORD],
                index: base + j as u64 - 1,
            });
            rest &= rest - 1;
        }
        self.end_word(word, rising_steps);
    }

    /// Bit `j` set: the sample before sample `j` of the word is a reversal
    /// (bit 0: the pending extreme), since every step of a word without a
    /// plateau rises or falls and a step that turns the direction confirms
    /// the sample before it.
    #[inline(always)]
    fn turns(&self, rising_steps: u64) -> u64 {
        rising_steps ^ ((rising_steps << 1) | u64::from(self.direction > 0))
    }

    /// After a word without a plateau: its last sample is the pending
    /// extreme, in the direction of the last step.
    #[inline(always)]
    fn end_word(&mut self, word: &[f64; WORD], rising_steps: u64) {
        let last = WORD - 1;
        self.pending = Some(Reversal {
            value: word[last],
            index: self.samples_seen + last as u64,
        });
        self.samples_seen += WORD as u64;
        self.direction = if (rising_steps >> last) & 1 == 1 { 1 } else { -1 };
    }

    /// Gate 0, per sample: the running extreme is always the previous sample,
    /// so the only loop-carried state is the direction and the index of the
    /// last sample that moved (a plateau's first sample); no floating-point
    /// dependency chain runs through the loop.
    #[inline(always)]
    pub(crate) fn extract_samples(&mut self, rest: &[f64], out: &mut [Reversal]) -> usize {
        let base = self.samples_seen;
        let pending = self.pending.unwrap_or_default();
        let mut previous = pending.value;
        let mut moved_index = pending.index;
        let mut rising = self.direction > 0;
        let mut m = 0;
        for (&x, k) in rest.iter().zip(base..) {
            let up = x > previous;
            let down = x < previous;
            out[m] = Reversal {
                value: previous,
                index: moved_index,
            };
            // Bitwise logic and a mask blend: nothing here becomes a branch.
            let reversed = (rising & down) | (!rising & up);
            let moved_mask = u64::from(up | down).wrapping_neg();
            m += usize::from(reversed);
            moved_index ^= (moved_index ^ k) & moved_mask;
            rising = up | (rising & !down);
            previous = x;
        }
        self.samples_seen += rest.len() as u64;
        // A trailing plateau keeps the extreme at its first sample.
        self.pending = Some(Reversal {
            value: previous,
            index: moved_index,
        });
        self.direction = if rising { 1 } else { -1 };
        m
    }

    /// Gate > 0: the running extreme, its index and the direction as selects.
    #[inline(always)]
    fn extract_gated(&mut self, rest: &[f64], out: &mut [Reversal]) -> usize {
        let base = self.samples_seen;
        let pending = self.pending.unwrap_or_default();
        let mut extreme = pending.value;
        let mut extreme_index = pending.index;
        let mut direction = f64::from(self.direction);
        let gate = self.hysteresis;
        let mut m = 0;
        for (k, &x) in rest.iter().enumerate() {
            let progress = (x - extreme) * direction;
            let extend = progress > 0.0;
            let reverse = progress < -gate;
            out[m] = Reversal {
                value: extreme,
                index: extreme_index,
            };
            m += usize::from(reverse);
            let take = extend | reverse;
            extreme = if take { x } else { extreme };
            extreme_index = if take { base + k as u64 } else { extreme_index };
            direction = if reverse { -direction } else { direction };
        }
        self.samples_seen += rest.len() as u64;
        self.pending = Some(Reversal {
            value: extreme,
            index: extreme_index,
        });
        self.direction = if direction > 0.0 { 1 } else { -1 };
        m
    }

    /// The start phase: records the first sample (a reversal) and waits until
    /// the signal leaves it by more than the gate. Returns the samples used.
    fn find_direction(&mut self, samples: &[f64], out: &mut [Reversal], n: &mut usize) -> usize {
        for (k, &x) in samples.iter().enumerate() {
            let index = self.samples_seen;
            self.samples_seen += 1;
            match self.start {
                None => {
                    let start = Reversal { value: x, index };
                    self.start = Some(start);
                    out[*n] = start;
                    *n += 1;
                }
                Some(start) => {
                    let delta = x - start.value;
                    if delta.abs() > self.hysteresis {
                        self.direction = if delta > 0.0 { 1 } else { -1 };
                        self.pending = Some(Reversal { value: x, index });
                        return k + 1;
                    }
                }
            }
        }
        samples.len()
    }

    /// The last extreme reached: the final reversal if the history ended now.
    pub fn pending(&self) -> Option<Reversal> {
        self.pending
    }
}

/// Takes reversals one at a time, in order, as
/// [`ReversalDetector::walk_word`] finds them.
pub(crate) trait TakeReversal {
    fn take(&mut self, reversal: Reversal);
}

/// The gate-0 word loop of one [`ReversalDetector::extract_with`] call as an
/// operation that [`pulp`] inlines whole into a function compiled with the
/// kernel's target features (a closure need not be inlined, and intrinsics
/// left outside such a function become calls).
#[cfg(target_arch = "x86_64")]
struct UngatedWords<'a, K> {
    detector: &'a mut ReversalDetector,
    kernel: K,
    samples: &'a [f64],
    out: &'a mut [Reversal],
}

#[cfg(target_arch = "x86_64")]
impl<K: StepKernel> NullaryFnOnce for UngatedWords<'_, K> {
    type Output = usize;

    #[inline(always)]
    fn call(self) -> usize {
        self.detector.extract_ungated(self.kernel, self.samples, self.out)
    }
}

/// [`UngatedWords`] for [`ReversalDetector::extract_checked_with`].
#[cfg(target_arch = "x86_64")]
struct CheckedWords<'a, K> {
    detector: &'a mut ReversalDetector,
    kernel: K,
    samples: &'a [f64],
    out: &'a mut [Reversal],
}

#[cfg(target_arch = "x86_64")]
impl<K: StepKernel> NullaryFnOnce for CheckedWords<'_, K> {
    type Output = Result<usize, usize>;

    #[inline(always)]
    fn call(self) -> Result<usize, usize> {
        self.detector
            .extract_ungated_checked(self.kernel, self.samples, self.out)
    }
}

/// All reversals of a complete history (the last extreme included), in order.
pub fn extract_reversals(samples: &[f64], hysteresis: f64) -> Vec<Reversal> {
    let mut detector = ReversalDetector::new(hysteresis);
    let mut out = vec![Reversal::default(); samples.len() + 1];
    let n = detector.extract(samples, &mut out);
    out.truncate(n);
    out.extend(detector.pending());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pairs(r: &[Reversal]) -> Vec<(f64, u64)> {
        r.iter().map(|r| (r.value, r.index)).collect()
    }

    /// ASTM E1049-85 section 3.1.5: reversals are the points where the first
    /// derivative changes sign; the first and last points count. A plateau's
    /// reversal is its first sample; monotone points are dropped.
    #[test]
    fn plateaus_and_monotone_points_are_not_reversals() {
        let samples = [0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 1.0, -1.0, -1.0, 0.5, 0.5];
        assert_eq!(
            pairs(&extract_reversals(&samples, 0.0)),
            vec![(0.0, 0), (2.0, 3), (-1.0, 7), (0.5, 9)]
        );
    }

    /// A constant history has only its starting point.
    #[test]
    fn constant_history_has_one_reversal() {
        assert_eq!(pairs(&extract_reversals(&[3.0; 5], 0.0)), vec![(3.0, 0)]);
    }

    /// The hysteresis gate drops wiggles not larger than the gate: the
    /// retreat 10 -> 9.5 (0.5 <= 1) is not a reversal, the peak moves on to 10.2.
    #[test]
    fn hysteresis_gate_drops_small_reversals() {
        let samples = [0.0, 0.4, 10.0, 9.5, 10.2, 0.0];
        assert_eq!(
            pairs(&extract_reversals(&samples, 1.0)),
            vec![(0.0, 0), (10.2, 4), (0.0, 5)]
        );
        assert_eq!(pairs(&extract_reversals(&samples, 0.0)).len(), 5);
    }

    /// One history fed in chunks through two kernels: every call's result
    /// (reversals written, or the error index) and the detector after it.
    fn run_kernel(kernel: WordKernel, samples: &[f64], sizes: &[usize], checked: bool) -> Vec<String> {
        let mut detector = ReversalDetector::new(0.0);
        let mut out = vec![Reversal::default(); samples.len() + 1];
        let mut log = Vec::new();
        let mut rest = samples;
        for &size in sizes.iter().cycle() {
            if rest.is_empty() {
                break;
            }
            let (chunk, next) = rest.split_at(size.min(rest.len()));
            let result = if checked {
                detector.extract_checked_with(kernel, chunk, &mut out)
            } else {
                Ok(detector.extract_with(kernel, chunk, &mut out))
            };
            let written = result.map(|n| pairs(&out[..n]));
            log.push(format!("{written:?} {detector:?}"));
            if written.is_err() {
                break;
            }
            rest = next;
        }
        log
    }

    /// Random-walk words (integer steps, so turns fall on every bit) with
    /// plateaus of random length and up to two of the `specials` at random
    /// places.
    fn words_with_plateaus_and(specials: Vec<f64>) -> impl Strategy<Value = Vec<f64>> {
        let steps = prop::collection::vec((-3i32..=3, 0u8..120), 1..700);
        let holes = prop::collection::vec((any::<prop::sample::Index>(), prop::sample::select(specials)), 0..3);
        (steps, holes).prop_map(|(steps, holes)| {
            let mut level = 0i32;
            let mut samples: Vec<f64> = steps
                .into_iter()
                .flat_map(|(step, hold)| {
                    level += if step == 0 { 1 } else { step };
                    let repeat = if hold == 0 { 2 + usize::from(hold % 3) } else { 1 };
                    std::iter::repeat_n(f64::from(level), repeat)
                })
                .collect();
            for (at, value) in holes {
                let k = at.index(samples.len());
                samples[k] = value;
            }
            samples
        })
    }

    /// The run-time detection picks the AVX2 kernel on a CPU that has it.
    #[test]
    fn detection_picks_avx2_where_available() {
        #[cfg(target_arch = "x86_64")]
        assert_eq!(
            matches!(WordKernel::detect(), WordKernel::Avx2(_)),
            std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        );
        #[cfg(not(target_arch = "x86_64"))]
        assert!(matches!(WordKernel::detect(), WordKernel::Portable));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// The detected kernel (AVX2 here) and the portable one: the same
        /// reversals, the same detector state after every chunk and the same
        /// first non-finite index, over words with and without plateaus,
        /// with NaN, infinities, signed zeros and steps that overflow (MAX to
        /// -MAX), checked and unchecked.
        #[test]
        fn detected_kernel_equals_portable_kernel(
            samples in words_with_plateaus_and(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 0.0, f64::MAX, -f64::MAX]),
            sizes in prop::collection::vec(1usize..300, 1..5),
        ) {
            let detected = WordKernel::detect();
            let checked = run_kernel(detected, &samples, &sizes, true);
            prop_assert_eq!(&checked, &run_kernel(WordKernel::Portable, &samples, &sizes, true));
            let first_bad = samples.iter().position(|x| !x.is_finite());
            prop_assert_eq!(checked.last().is_some_and(|l| l.starts_with("Err")), first_bad.is_some());
            if first_bad.is_none() {
                prop_assert_eq!(run_kernel(detected, &samples, &sizes, false), checked.clone());
                prop_assert_eq!(run_kernel(WordKernel::Portable, &samples, &sizes, false), checked);
            }
        }
    }
}
