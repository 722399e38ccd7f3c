//! The step masks of one 64-sample word of the ungated reversal extraction
//! ([`super::ReversalDetector`]): bit `j` of `rising` is set when sample `j`
//! exceeds its predecessor (the predecessor of sample 0 is the pending
//! extreme), and `irregular` flags a word the bit-mask path must not take: one
//! with a repeated sample (a plateau), or, when the word is checked, one with
//! a non-finite sample.
//!
//! Two kernels build the same masks. The portable one compares sample by
//! sample and shifts each result into place. The AVX2 one (x86-64, detected at
//! run time, through `pulp`'s safe intrinsics) compares four samples against
//! their four predecessors at once and collects the four sign bits of the
//! result with one `movemask`; repeats and non-finite samples are folded into
//! one vector (`x == previous` compares OR-ed with `x - x`, which is +0 for a
//! finite `x` and NaN otherwise) that is tested once per word.

use super::finite::all_finite;

/// Samples per bit-mask word.
pub const WORD: usize = 64;

/// The masks of one word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepMasks {
    /// Bit `j`: sample `j` is greater than sample `j - 1`.
    pub rising: u64,
    /// The word holds a repeated sample or (checked words only) a non-finite
    /// one; `rising` is then not to be used.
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
    use core::arch::x86_64::{__m256d, __m256i, _CMP_EQ_OQ, _CMP_GT_OQ};

    use pulp::x86::V3;

    use super::{StepKernel, StepMasks, WORD};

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
            // current[g] = samples 4g..4g+4, shifted[g] = samples 4g+3..4g+7
            // (the predecessors of current[g + 1]).
            let (current, _) = word.as_chunks::<4>();
            let (shifted, _) = word[3..].as_chunks::<4>();
            let mut rising = 0u64;
            let mut odd = avx._mm256_setzero_pd();
            let mut step = |g: usize, x: __m256d, before: __m256d| {
                let up = avx._mm256_cmp_pd::<_CMP_GT_OQ>(x, before);
                rising |= u64::from(avx._mm256_movemask_pd(up) as u32) << (4 * g);
                odd = avx._mm256_or_pd(odd, avx._mm256_cmp_pd::<_CMP_EQ_OQ>(x, before));
                if CHECKED {
                    odd = avx._mm256_or_pd(odd, avx._mm256_sub_pd(x, x));
                }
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
            let odd: __m256i = pulp::cast(odd);
            StepMasks {
                rising,
                irregular: avx._mm256_testz_si256(odd, odd) == 0,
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

    /// The AVX2 masks are the portable masks bit for bit, checked and
    /// unchecked, on words with repeats, signed zeros, NaN and infinities
    /// anywhere (rare, so that most words are regular), and any value before
    /// the word.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_masks_equal_portable_masks() {
        use proptest::prelude::*;
        let Some(avx2) = Avx2Steps::detect() else {
            return;
        };
        // A walk of non-zero steps; rarely a repeat or a special value.
        let specials = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, f64::MAX];
        let word = prop::collection::vec((1i32..=3, any::<bool>(), 0usize..300), WORD).prop_map(move |steps| {
            let mut word = [0.0; WORD];
            let mut level = 0i32;
            for (j, (size, up, kind)) in steps.into_iter().enumerate() {
                level += if up { size } else { -size };
                word[j] = match kind {
                    0..5 => specials[kind],
                    5 => word[j.saturating_sub(1)],
                    _ => f64::from(level),
                };
            }
            word
        });
        proptest!(ProptestConfig::with_cases(2000), |(word in word, previous in -4.0f64..4.0)| {
            let previous = previous.round();
            prop_assert_eq!(avx2.masks::<true>(&word, previous), PortableSteps.masks::<true>(&word, previous));
            prop_assert_eq!(avx2.masks::<false>(&word, previous), PortableSteps.masks::<false>(&word, previous));
        });
    }
}
