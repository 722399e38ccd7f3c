//! A duty cycle split where its telemetry stops. A gap between two samples
//! longer than the limit means the machine was off, so each stretch of
//! samples becomes a duty cycle of its own (times counted from its first
//! sample) and the silence in between is never simulated: the simulated
//! time is at most the samples received times the limit. The asset's
//! rainflow history goes on across the gap as it does between any two duty
//! cycles.

use hydrotwin_core::twin::{Channel, DutyCycle};
use thiserror::Error;

/// One stretch of samples without a long gap.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Index of its first sample in the duty cycle it was cut from.
    pub first: usize,
    /// Time of its first sample in that duty cycle, s.
    pub offset_s: f64,
    /// Its samples, times from its first one.
    pub duty: DutyCycle,
}

/// Why a duty cycle cannot be split into simulable stretches.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SegmentError {
    /// A sample with a long gap on both sides (or at an end): nothing to simulate.
    #[error(
        "sample {sample} stands alone between gaps of {before_s} s and {after_s} s (longer than {max_gap_s} s); a duty cycle needs two samples or more"
    )]
    LoneSample {
        sample: usize,
        before_s: f64,
        after_s: f64,
        max_gap_s: f64,
    },
    /// More stretches than one upload may make.
    #[error(
        "{count} stretches between gaps longer than {max_gap_s} s, more than the limit of {limit} (the one from sample {sample} is the first beyond it)"
    )]
    TooMany {
        count: usize,
        limit: usize,
        sample: usize,
        max_gap_s: f64,
    },
}

impl SegmentError {
    /// The sample the error is about.
    pub fn sample(&self) -> usize {
        match self {
            SegmentError::LoneSample { sample, .. } | SegmentError::TooMany { sample, .. } => *sample,
        }
    }
}

/// Splits `duty` (times strictly increasing) after every step longer than
/// `max_gap_s`, into at most `limit` segments. The first segment keeps its
/// times as they are; later ones count from their first sample, rounded to
/// the microsecond (as epoch offsets are, so decimal rates stay exact).
pub fn split_at_gaps(duty: &DutyCycle, max_gap_s: f64, limit: usize) -> Result<Vec<Segment>, SegmentError> {
    let t = &duty.time_s;
    let mut starts = vec![0];
    starts.extend((1..t.len()).filter(|&i| t[i] - t[i - 1] > max_gap_s));
    let count = starts.len();
    if count > limit {
        return Err(SegmentError::TooMany {
            count,
            limit,
            sample: starts[limit],
            max_gap_s,
        });
    }
    let gap = |i: usize| {
        if i == 0 || i >= t.len() {
            f64::INFINITY
        } else {
            t[i] - t[i - 1]
        }
    };
    let mut out = Vec::with_capacity(count);
    for (k, &first) in starts.iter().enumerate() {
        let end = starts.get(k + 1).copied().unwrap_or(t.len());
        if end - first < 2 {
            return Err(SegmentError::LoneSample {
                sample: first,
                before_s: gap(first),
                after_s: gap(end),
                max_gap_s,
            });
        }
        let offset_s = t[first];
        let time_s = if count == 1 {
            t.clone()
        } else {
            t[first..end]
                .iter()
                .map(|x| ((x - offset_s) * 1e6).round() / 1e6)
                .collect()
        };
        let channels = duty
            .channels
            .iter()
            .map(|c| Channel {
                name: c.name.clone(),
                values: c.values[first..end].to_vec(),
            })
            .collect();
        out.push(Segment {
            first,
            offset_s,
            duty: DutyCycle { time_s, channels },
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn duty(times: &[f64]) -> DutyCycle {
        DutyCycle {
            time_s: times.to_vec(),
            channels: vec![Channel {
                name: "spool_lift_pct".into(),
                values: (0..times.len()).map(|i| i as f64).collect(),
            }],
        }
    }

    /// Without a long gap the duty cycle is one segment, bit for bit.
    #[test]
    fn no_gap_is_one_segment_unchanged() {
        let d = duty(&[0.0, 0.1, 0.2, 5.2]);
        assert_eq!(
            split_at_gaps(&d, 5.0, 10).unwrap(),
            vec![Segment {
                first: 0,
                offset_s: 0.0,
                duty: d.clone()
            }]
        );
    }

    /// A 3000 s gap makes two segments; the second counts from its first
    /// sample and carries its own values.
    #[test]
    fn a_long_gap_makes_two_segments() {
        let d = duty(&[0.0, 0.01, 0.02, 3000.0, 3000.01]);
        let s = split_at_gaps(&d, 5.0, 10).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!((s[1].first, s[1].offset_s), (3, 3000.0));
        assert_eq!(s[1].duty.time_s, vec![0.0, 0.01]);
        assert_eq!(s[1].duty.channels[0].values, vec![3.0, 4.0]);
        assert_eq!(s[0].duty.time_s, vec![0.0, 0.01, 0.02]);
    }

    /// A sample alone between gaps, or alone at the end, is an error naming it;
    /// so is one stretch more than the limit.
    #[test]
    fn lone_samples_and_too_many_segments_are_errors() {
        let e = split_at_gaps(&duty(&[0.0, 0.1, 50.0, 100.0, 100.1]), 5.0, 10).unwrap_err();
        assert_eq!(e.sample(), 2);
        assert!(e.to_string().contains("49.9 s and 50 s"), "{e}");
        let e = split_at_gaps(&duty(&[0.0, 0.1, 50.0]), 5.0, 10).unwrap_err();
        assert!(matches!(e, SegmentError::LoneSample { sample: 2, after_s, .. } if after_s.is_infinite()));
        let e = split_at_gaps(&duty(&[0.0, 0.1, 50.0, 50.1, 100.0, 100.1]), 5.0, 2).unwrap_err();
        assert_eq!(
            e,
            SegmentError::TooMany {
                count: 3,
                limit: 2,
                sample: 4,
                max_gap_s: 5.0
            }
        );
    }
}
