//! Lifts from a payload's force balance: the load-carrying segments of a
//! duty cycle and the mass of each, by least squares.
//!
//! Per sample `i` the force balance gives, for each cylinder `c`, the
//! measured hydraulic force `F_ci`, the force the model needs without
//! payload `F0_ci` and its sensitivity to the payload mass `G_ci`
//! (`F = F0 + m G`, see `force_balance`). The mass that the sample alone
//! implies is the least-squares `m_i = sum_c G_ci (F_ci - F0_ci) / sum_c G_ci^2`.
//!
//! 1. Segments: runs of samples whose moving median of `m_i` (over
//!    [`MEDIAN_WINDOW_S`]) exceeds [`DETECTION_SHARE`] of the rated mass;
//!    runs closer than the transfer time merge, runs shorter than it are
//!    dropped.
//! 2. Pick-up and set-down: the weight passes over the transfer time `T`
//!    by a smoothstep, so half of it is carried at its middle; the time the
//!    median crosses half the segment's mass, less `T / 2`, is the start of
//!    the transfer.
//! 3. Mass: least squares over the fully carried samples,
//!    `m = sum_ic w_i G_ci (F_ci - F0_ci) / sum_ic w_i G_ci^2`, first with
//!    equal weights, then with weights `w_i` that fall where the samples
//!    scatter about that first fit more than usual (`scatter_weights`).
//!    Its standard error comes from batch means ([`BATCHES`] consecutive
//!    batches), because the residuals of neighbouring samples are
//!    correlated (the structure's own oscillation, friction):
//!    `se = sd(batch means) / sqrt(batches)`. A segment whose mass is less
//!    than [`SIGNIFICANCE`] standard errors is dropped.

/// Share of the rated mass above which a sample counts as carrying.
pub const DETECTION_SHARE: f64 = 0.03;

/// Width of the moving median that detection looks at, s.
pub const MEDIAN_WINDOW_S: f64 = 0.1;

/// Batches of the standard error.
pub const BATCHES: usize = 8;

/// Standard errors a segment's mass must exceed to be a lift: below, the
/// run above the threshold is the balance's misfit (the inertia of an
/// abrupt stop that the balance at 0.1 s knots smooths), not a payload.
pub const SIGNIFICANCE: f64 = 2.0;

/// The force balance of one sample.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceSample {
    /// Time, s.
    pub t: f64,
    /// Per cylinder: measured force minus the model's force without payload, N.
    pub excess_n: Vec<f64>,
    /// Per cylinder: the force per kg of payload, N/kg.
    pub per_kg: Vec<f64>,
}

impl ForceSample {
    /// The payload this sample alone implies, kg (`None` when no cylinder feels the payload).
    pub fn mass(&self) -> Option<f64> {
        let (num, den) = self.sums();
        (den > 0.0).then(|| num / den)
    }

    fn sums(&self) -> (f64, f64) {
        self.excess_n
            .iter()
            .zip(&self.per_kg)
            .fold((0.0, 0.0), |(n, d), (e, g)| (n + g * e, d + g * g))
    }
}

/// A lift found in the data.
#[derive(Clone, Debug, PartialEq)]
pub struct DetectedLift {
    /// Start of the pick-up transfer, s (`None`: carried from the first sample).
    pub pick_up_s: Option<f64>,
    /// Start of the set-down transfer, s (`None`: carried to the last sample).
    pub set_down_s: Option<f64>,
    /// Least-squares mass, kg.
    pub mass_kg: f64,
    /// Its standard error, kg.
    pub standard_error_kg: f64,
    /// Fully carried samples it was fitted on.
    pub samples: usize,
}

fn moving_median(t: &[f64], m: &[f64], window: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.len());
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut buf = Vec::new();
    for i in 0..m.len() {
        while t[lo] < t[i] - 0.5 * window {
            lo += 1;
        }
        while hi < m.len() && t[hi] <= t[i] + 0.5 * window {
            hi += 1;
        }
        buf.clear();
        buf.extend_from_slice(&m[lo..hi]);
        buf.sort_by(f64::total_cmp);
        out.push(buf[buf.len() / 2]);
    }
    out
}

/// First time in `range` (forward or backward over sample indices) where
/// `median` crosses `level`, linearly interpolated.
fn crossing(t: &[f64], median: &[f64], level: f64, indices: impl Iterator<Item = usize>) -> Option<f64> {
    let mut prev: Option<usize> = None;
    for i in indices {
        if let Some(p) = prev
            && (median[p] - level) * (median[i] - level) <= 0.0
            && median[p] != median[i]
        {
            let s = (level - median[p]) / (median[i] - median[p]);
            return Some(t[p] + s * (t[i] - t[p]));
        }
        prev = Some(i);
    }
    None
}

/// Width of the window over which the scatter of the single-sample
/// masses about a first fit weighs the samples, s.
pub const SCATTER_WINDOW_S: f64 = 0.2;

/// Weights of `samples` for the second fit about `mass`: the inverse of
/// the local mean square of the single-sample masses' deviation from it
/// (over [`SCATTER_WINDOW_S`]), no larger than the inverse of its median.
/// Where the balance leaves something out (the structure ringing after a
/// start, which the balance at the measured strokes does not see), the
/// deviation is large and correlated over a few tenths of a second: those
/// samples count less; calm samples all weigh the same.
fn scatter_weights(samples: &[&ForceSample], mass: f64) -> Vec<f64> {
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let sq: Vec<f64> = samples
        .iter()
        .map(|s| s.mass().map_or(0.0, |m| (m - mass).powi(2)))
        .collect();
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    let mut local = Vec::with_capacity(sq.len());
    for i in 0..sq.len() {
        while hi < sq.len() && t[hi] <= t[i] + 0.5 * SCATTER_WINDOW_S {
            sum += sq[hi];
            hi += 1;
        }
        while t[lo] < t[i] - 0.5 * SCATTER_WINDOW_S {
            sum -= sq[lo];
            lo += 1;
        }
        local.push((sum / (hi - lo) as f64).max(0.0));
    }
    let mut sorted = local.clone();
    sorted.sort_by(f64::total_cmp);
    let floor = sorted[sorted.len() / 2].max(f64::MIN_POSITIVE);
    local.iter().map(|&v| floor / v.max(floor)).collect()
}

/// Weighted least-squares sums `(sum w G (F - F0), sum w G^2)`.
fn weighted_sums(samples: &[&ForceSample], weights: &[f64]) -> (f64, f64) {
    samples.iter().zip(weights).fold((0.0, 0.0), |(n, d), (s, w)| {
        let (a, b) = s.sums();
        (n + w * a, d + w * b)
    })
}

/// Least-squares mass and batch-means standard error over `samples`:
/// a first fit with equal weights, then one weighted by
/// [`scatter_weights`] about it.
fn fit(samples: &[&ForceSample], weighted: bool) -> Option<(f64, f64)> {
    let ones = vec![1.0; samples.len()];
    let (num, den) = weighted_sums(samples, &ones);
    if den <= 0.0 {
        return None;
    }
    let weights = if weighted {
        scatter_weights(samples, num / den)
    } else {
        ones
    };
    let (num, den) = weighted_sums(samples, &weights);
    if den <= 0.0 {
        return None;
    }
    let mass = num / den;
    let per_batch = samples.len() / BATCHES;
    let se = if per_batch >= 2 {
        let means: Vec<f64> = samples
            .chunks(per_batch)
            .zip(weights.chunks(per_batch))
            .take(BATCHES)
            .filter_map(|(c, w)| {
                let (n, d) = weighted_sums(c, w);
                (d > 0.0).then(|| n / d)
            })
            .collect();
        let k = means.len() as f64;
        let mean = means.iter().sum::<f64>() / k;
        let var = means.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0).max(1.0);
        (var / k).sqrt()
    } else {
        // too few samples for batches: the scatter of the single-sample masses
        let masses: Vec<f64> = samples.iter().filter_map(|s| s.mass()).collect();
        let var = masses.iter().map(|x| (x - mass).powi(2)).sum::<f64>() / (masses.len() as f64 - 1.0).max(1.0);
        (var / masses.len().max(1) as f64).sqrt()
    };
    Some((mass, se))
}

/// The lifts in `samples` (time order) of a payload of rated mass
/// `rated_kg` whose weight passes over `transfer_s` (module docs); with
/// `weighted` the second, scatter-weighted fit and the significance test
/// (for the balance of the measured motion), else one fit with equal weights.
pub fn detect_lifts(samples: &[ForceSample], rated_kg: f64, transfer_s: f64, weighted: bool) -> Vec<DetectedLift> {
    let usable: Vec<&ForceSample> = samples.iter().filter(|s| s.mass().is_some()).collect();
    if usable.len() < 3 {
        return Vec::new();
    }
    let t: Vec<f64> = usable.iter().map(|s| s.t).collect();
    let m: Vec<f64> = usable.iter().filter_map(|s| s.mass()).collect();
    let median = moving_median(&t, &m, MEDIAN_WINDOW_S);
    let threshold = DETECTION_SHARE * rated_kg;
    // runs above the threshold
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut start = None;
    for i in 0..median.len() {
        match (start, median[i] > threshold) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                runs.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        runs.push((s, median.len() - 1));
    }
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for r in runs {
        match merged.last_mut() {
            Some(last) if t[r.0] - t[last.1] < transfer_s => last.1 = r.1,
            _ => merged.push(r),
        }
    }
    let last = t.len() - 1;
    let mut lifts = Vec::new();
    for (a, b) in merged {
        let open_start = a == 0;
        let open_end = b == last;
        if t[b] - t[a] < transfer_s && !(open_start || open_end) {
            continue;
        }
        // a first guess of the mass from the run's inside, for the half level
        let inner: Vec<&ForceSample> = usable[a..=b]
            .iter()
            .copied()
            .filter(|s| (open_start || s.t >= t[a] + transfer_s) && (open_end || s.t <= t[b] - transfer_s))
            .collect();
        let guess_samples = if inner.is_empty() {
            usable[a..=b].to_vec()
        } else {
            inner
        };
        let Some((guess, _)) = fit(&guess_samples, weighted) else {
            continue;
        };
        let half = 0.5 * guess;
        let pick_up_s = (!open_start).then(|| {
            let from = a.saturating_sub(1);
            crossing(&t, &median, half, from..=b).unwrap_or(t[a]) - 0.5 * transfer_s
        });
        let set_down_s = (!open_end).then(|| {
            let to = (b + 1).min(last);
            crossing(&t, &median, half, (a..=to).rev()).unwrap_or(t[b]) - 0.5 * transfer_s
        });
        let carried: Vec<&ForceSample> = usable[a..=b]
            .iter()
            .copied()
            .filter(|s| pick_up_s.is_none_or(|p| s.t >= p + transfer_s) && set_down_s.is_none_or(|d| s.t <= d))
            .collect();
        let fit_on = if carried.len() >= 3 { carried } else { guess_samples };
        let Some((mass_kg, standard_error_kg)) = fit(&fit_on, weighted) else {
            continue;
        };
        if weighted && mass_kg < SIGNIFICANCE * standard_error_kg {
            // not told apart from no payload: the balance's own misfit
            continue;
        }
        lifts.push(DetectedLift {
            pick_up_s,
            set_down_s,
            mass_kg,
            standard_error_kg,
            samples: fit_on.len(),
        });
    }
    lifts
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smoothstep transfer of `m` kg starting at `t0` over `tr` s.
    fn ramp(t: f64, t0: f64, tr: f64) -> f64 {
        let s = ((t - t0) / tr).clamp(0.0, 1.0);
        s * s * (3.0 - 2.0 * s)
    }

    /// Two cylinders feel a payload through levers of 12 and 4 N/kg; two
    /// lifts (700 kg 1.0-4.0 s, 450 kg 6.0-9.0 s) with 500 N of
    /// deterministic "noise" per cylinder: the lifts are found at their
    /// transfer starts (within one sample) and their masses within the
    /// noise's least-squares share, with a standard error of that size.
    #[test]
    fn two_lifts_are_found_with_their_masses() {
        let (g1, g2) = (12.0, 4.0);
        let transfer = 0.5;
        let samples: Vec<ForceSample> = (0..1100)
            .map(|k| {
                let t = k as f64 * 0.01;
                let m = 700.0 * (ramp(t, 1.0, transfer) - ramp(t, 4.0, transfer))
                    + 450.0 * (ramp(t, 6.0, transfer) - ramp(t, 9.0, transfer));
                let noise = 500.0 * ((k as f64) * 1.7).sin();
                ForceSample {
                    t,
                    excess_n: vec![m * g1 + noise, m * g2 - noise],
                    per_kg: vec![g1, g2],
                }
            })
            .collect();
        let lifts = detect_lifts(&samples, 1000.0, transfer, false);
        assert_eq!(lifts.len(), 2, "{lifts:?}");
        for (lift, (p, d, m)) in lifts.iter().zip([(1.0, 4.0, 700.0), (6.0, 9.0, 450.0)]) {
            assert!((lift.pick_up_s.unwrap() - p).abs() < 0.02, "{lift:?}");
            assert!((lift.set_down_s.unwrap() - d).abs() < 0.02, "{lift:?}");
            // noise of 500 N against 12.6 N/kg of lever: at most ~40 kg per
            // sample, averaging to a few kg over 250 samples
            assert!((lift.mass_kg - m).abs() < 5.0, "{lift:?}");
            assert!(lift.standard_error_kg < 5.0, "{lift:?}");
        }
    }

    /// Carried from the first to the last sample: one open lift; nothing
    /// carried: no lift.
    #[test]
    fn open_and_empty_histories() {
        let make = |m: f64| -> Vec<ForceSample> {
            (0..200)
                .map(|k| ForceSample {
                    t: k as f64 * 0.01,
                    excess_n: vec![m * 10.0 + 20.0 * ((k as f64) * 2.3).sin()],
                    per_kg: vec![10.0],
                })
                .collect()
        };
        let lifts = detect_lifts(&make(900.0), 1000.0, 0.5, false);
        assert_eq!(lifts.len(), 1);
        assert_eq!((lifts[0].pick_up_s, lifts[0].set_down_s), (None, None));
        assert!((lifts[0].mass_kg - 900.0).abs() < 1.0);
        assert!(detect_lifts(&make(0.0), 1000.0, 0.5, false).is_empty());
        // and weighted: the same lift (equal scatter throughout), nothing when empty
        let weighted = detect_lifts(&make(900.0), 1000.0, 0.5, true);
        assert!((weighted[0].mass_kg - 900.0).abs() < 1.0);
        assert!(detect_lifts(&make(0.0), 1000.0, 0.5, true).is_empty());
    }
}
