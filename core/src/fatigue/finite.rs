//! Finiteness checks of raw samples: rainflow counting rejects NaN and
//! infinities, since neither has a place in a load history (every range and
//! mean through them would be NaN or infinite).

/// Index of the first non-finite sample; a branch-free scan per block so the
/// check vectorises. [`super::RainflowCounter::feed`] runs it over the whole
/// chunk before counting any of it.
pub fn first_non_finite(samples: &[f64]) -> Option<usize> {
    const SCAN: usize = 1024;
    for (b, block) in samples.chunks(SCAN).enumerate() {
        let all_finite = block.iter().fold(true, |ok, x| ok & x.is_finite());
        if !all_finite {
            return block.iter().position(|x| !x.is_finite()).map(|k| b * SCAN + k);
        }
    }
    None
}

/// Whether every sample of a word is finite: one branch-free fold, so the
/// check vectorises (a mask and a compare per two samples).
#[inline(always)]
pub fn all_finite<const N: usize>(word: &[f64; N]) -> bool {
    word.iter().fold(true, |ok, x| ok & x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every finite value (the largest, the smallest subnormal, signed
    /// zeros) passes; +-inf and NaN fail at any position of the word, and
    /// the scan names the position.
    #[test]
    fn word_check_finds_every_non_finite_value_anywhere() {
        let mut word = [0.0f64; 64];
        for (j, x) in word.iter_mut().enumerate() {
            *x = match j % 4 {
                0 => f64::MAX,
                1 => -f64::MIN_POSITIVE * f64::EPSILON,
                2 => -0.0,
                _ => j as f64 * -1e300,
            };
        }
        assert!(all_finite(&word));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for j in 0..64 {
                let mut w = word;
                w[j] = bad;
                assert!(!all_finite(&w), "{bad} at {j}");
                assert_eq!(first_non_finite(&w), Some(j));
            }
        }
    }
}
