//! The step masks of one 64-sample word of the ungated reversal extraction
//! ([`super::ReversalDetector`]): bit `j` of `rising` is set when sample `j`
//! exceeds its predecessor (the predecessor of sample 0 is the pending
//! extreme), and `irregular` flags a word the bit-mask path must not take: one
//! with a repeated sample (a plateau), or, when the word is checked, one with
//! a non-finite sample.
//!
//! Two kernels. The portable one compares sample by sample and shifts each
//! result into place. The AVX2 one (x86-64, detected at run time, through
//! `pulp`'s safe intrinsics) subtracts from four samples their four
//! predecessors at once: between finite samples the rounded difference has
//! the sign of the step and is zero only for a repeat (gradual underflow), so
//! one `movemask` of the differences gives four bits of the falling mask, and
//! `d == d + d` (unordered counts as equal) flags a zero, infinite or NaN
//! difference: a repeat, a non-finite sample (always, checked or not) or a
//! step that overflows. The flags are OR-ed into one vector tested once per
//! word. A flagged word takes the exact per-sample loop, so the extra flags
//! cost time on such words, never exactness. It also prefetches the cache
//! lines a few words ahead, which keeps the loads from stalling on memory.

use super::finite::all_finite;

/// Samples per bit-mask word.
pub const WORD: usize = 64;

/// The masks of one word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepMasks {
    /// Bit `j`: sample `j` is greater than sample `j - 1`.
    pub rising: u64,
    /// The word holds a repeated sample or (checked words only) a non-finite
    /// one, and then `rising` is not to be used. A kernel may flag more
    /// words (see the module doc): they take the per-sample loop, exact for
    /// every word.
    pub irregular: bool,
}

/// Builds the [`StepMasks`] of a word; `CHECKED` adds the finiteness test.
pub trait StepKernel: Copy {
    /// The masks of `word`, whose first sample follows `previous`.
    fn masks<const CHECKED: bool>(self, word: &[f64; WORD], previous: f64) -> StepMasks;
}

/// The portable kernel: scalar compares and shifts.
#[derive(Debug, Clone, Copy, Default)]
pub struct PortableSteps;

impl StepKernel for PortableSteps {
    #[inline(always)]
    fn masks<const CHECKED: bool>(self, word: &[f64; WORD], previous: f64) -> StepMasks {
        // Bit j compares sample j with its predecessor (written with indices
        // so that the compares vectorise).
        let mut rising = u64::from(word[0] > previous);
        let mut repeats = u64::from(word[0] == previous);
        for j in 1..WORD {
            rising |= u64::from(word[j] > word[j - 1]) << j;
            repeats |= u64::from(word[j] == word[j - 1]) << j;
        }
        StepMasks {
            rising,
            irregular: repeats != 0 || (CHECKED && !all_finite(word)),
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx2::Avx2Steps;

/// The kernel an extraction call runs its words with.
#[derive(Debug, Clone, Copy)]
pub enum WordKernel {
    /// [`PortableSteps`], on every target.
    Portable,
    /// [`Avx2Steps`], the whole word loop compiled with AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2Steps),
}

impl WordKernel {
    /// The fastest kernel this CPU runs: AVX2 where detected, else portable.
    #[inline]
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = Avx2Steps::detect() {
            return WordKernel::Avx2(avx2);
        }
        WordKernel::Portable
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use core::arch::x86_64::{__m256d, _CMP_EQ_UQ};

    use pulp::x86::V3;

    use super::{StepKernel, StepMasks, WORD};

    /// Samples between a word and the cache lines fetched while it is read.
    const PREFETCH_AHEAD: usize = 256;

    /// The AVX2 kernel; holding one proves the CPU has AVX2.
    #[derive(Debug, Clone, Copy)]
    pub struct Avx2Steps(pub V3);

    impl Avx2Steps {
        /// The kernel if this CPU has AVX2 (detected once, then cached).
        #[inline]
        pub fn detect() -> Option<Self> {
            V3::try_new().map(Avx2Steps)
        }
    }

    impl StepKernel for Avx2Steps {
        /// Compiled with AVX2 only where inlined into [`V3::vectorize`].
        #[inline(always)]
        fn masks<const CHECKED: bool>(self, word: &[f64; WORD], previous: f64) -> StepMasks {
            let (avx, avx2) = (self.0.avx, self.0.avx2);
            for line in 0..WORD / 8 {
                let ahead = word.as_ptr().wrapping_add(PREFETCH_AHEAD + 8 * line);
                self.0
                    .sse
                    ._mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(ahead.cast());
            }
            // current[g] = samples 4g..4g+4, shifted[g] = samples 4g+3..4g+7
            // (the predecessors of current[g + 1]).
            let (current, _) = word.as_chunks::<4>();
            let (shifted, _) = word[3..].as_chunks::<4>();
            let mut falling = 0u64;
            let mut odd = avx._mm256_setzero_pd();
            let mut step = |g: usize, x: __m256d, before: __m256d| {
                // Between finite samples the rounded difference has the sign
                // of the step and is zero only for a repeat (gradual
                // underflow). It is infinite or NaN when x is not finite (the
                // predecessor is) or when the step overflows; d == d + d
                // (unordered counts) flags zero, infinite and NaN at once.
                let d = avx._mm256_sub_pd(x, before);
                falling |= u64::from(avx._mm256_movemask_pd(d) as u32) << (4 * g);
                odd = avx._mm256_or_pd(odd, avx._mm256_cmp_pd::<_CMP_EQ_UQ>(d, avx._mm256_add_pd(d, d)));
            };
            // Predecessors of samples 0..4: (previous, w0, w1, w2).
            let first: __m256d = pulp::cast(current[0]);
            let lagged = avx2._mm256_permute4x64_pd::<0b10_01_00_00>(first);
            step(
                0,
                first,
                avx._mm256_blend_pd::<0b0001>(lagged, avx._mm256_set1_pd(previous)),
            );
            for (g, (x, before)) in current[1..].iter().zip(shifted).enumerate() {
                step(g + 1, pulp::cast(*x), pulp::cast(*before));
            }
            StepMasks {
                // Opaque to the optimiser, so the sign masks are taken while
                // the differences are in registers, not moved past the
                // caller's branch on `irregular` with the 16 differences
                // spilled to the stack until then.
                rising: !std::hint::black_box(falling),
                irregular: avx._mm256_movemask_pd(odd) != 0,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bit j of `rising` is `word[j] > word[j - 1]` (word[-1] = previous),
    /// checked on a word that rises at every third step and falls otherwise;
    /// a repeat and each non-finite value mark the word irregular.
    #[test]
    fn portable_masks_follow_the_definition() {
        let mut word = [0.0f64; WORD];
        let mut expected = 0u64;
        let mut x = 0.0;
        for (j, w) in word.iter_mut().enumerate() {
            let up = j % 3 == 0;
            x += if up { 1.5 } else { -1.0 };
            *w = x;
            expected |= u64::from(up) << j;
        }
        let masks = PortableSteps.masks::<true>(&word, 0.0);
        assert_eq!(
            masks,
            StepMasks {
                rising: expected,
                irregular: false
            }
        );
        let mut repeated = word;
        repeated[40] = repeated[39];
        assert!(PortableSteps.masks::<false>(&repeated, 0.0).irregular);
        assert!(PortableSteps.masks::<false>(&word, word[0]).irregular);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut w = word;
            w[63] = bad;
            assert!(PortableSteps.masks::<true>(&w, 0.0).irregular, "{bad}");
        }
    }

    /// The AVX2 kernel flags exactly the words with a step difference that
    /// is zero (a repeat) or not finite (a non-finite sample, or a step that
    /// overflows: MAX to -MAX), so every word the portable kernel flags; on
    /// the words it does not flag its `rising` is the portable one bit for
    /// bit. Words with rare repeats, signed zeros, +-MAX, NaN and infinities
    /// (most words regular), checked and unchecked.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_masks_agree_with_portable_masks() {
        use proptest::prelude::*;
        let Some(avx2) = Avx2Steps::detect() else {
            return;
        };
        // A walk of non-zero steps; rarely a repeat or a special value.
        let specials = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, f64::MAX, -f64::MAX];
        let word = prop::collection::vec((1i32..=3, any::<bool>(), 0usize..300), WORD).prop_map(move |steps| {
            let mut word = [0.0; WORD];
            let mut level = 0i32;
            for (j, (size, up, kind)) in steps.into_iter().enumerate() {
                level += if up { size } else { -size };
                word[j] = match kind {
                    0..6 => specials[kind],
                    6 => word[j.saturating_sub(1)],
                    _ => f64::from(level),
                };
            }
            word
        });
        proptest!(ProptestConfig::with_cases(3000), |(word in word, previous in -4i32..4)| {
            let previous = f64::from(previous);
            let odd_step = (0..WORD).any(|j| {
                let d = word[j] - if j == 0 { previous } else { word[j - 1] };
                d == 0.0 || !d.is_finite()
            });
            for (avx, portable) in [
                (avx2.masks::<true>(&word, previous), PortableSteps.masks::<true>(&word, previous)),
                (avx2.masks::<false>(&word, previous), PortableSteps.masks::<false>(&word, previous)),
            ] {
                prop_assert_eq!(avx.irregular, odd_step);
                prop_assert!(avx.irregular || !portable.irregular);
                if !avx.irregular {
                    prop_assert_eq!(avx.rising, portable.rising);
                }
            }
        });
    }
}
