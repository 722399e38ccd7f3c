//! Input signals: known functions of time that elements read (valve spool
//! commands, rod lengths, pump flows, measured pressures). A table signal
//! carries its own breakpoints so the time integrator can land on them.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Index of a signal in [`Signals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SignalId(pub usize);

/// How a table is interpolated between its points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Hold the value of the last point (valve switching).
    Step,
    /// Straight lines between points (a linear ramp).
    Linear,
    /// Cubic Hermite with zero slope at every point, `3 s^2 - 2 s^3`
    /// (the smooth ramp of seed 000 simulation case 2).
    Smoothstep,
}

/// A known function of time. Outside the table range the end values hold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Signal {
    /// A constant value.
    Constant {
        /// The value (SI).
        value: f64,
    },
    /// A table of `(time, value)` points.
    Table {
        /// Strictly increasing times, s.
        times: Vec<f64>,
        /// Values (SI), one per time.
        values: Vec<f64>,
        /// Interpolation between points.
        interpolation: Interpolation,
    },
}

/// Faults in a signal definition.
#[derive(Debug, Error, PartialEq)]
pub enum SignalError {
    /// The table has no points.
    #[error("signal table is empty")]
    Empty,
    /// Times and values differ in length.
    #[error("signal table has {times} times but {values} values")]
    LengthMismatch {
        /// Number of times.
        times: usize,
        /// Number of values.
        values: usize,
    },
    /// A time or value is not finite.
    #[error("signal table point {index} is not finite")]
    NotFinite {
        /// Index of the point.
        index: usize,
    },
    /// Times do not increase.
    #[error("signal table times must increase strictly (point {index})")]
    NotIncreasing {
        /// Index of the first offending point.
        index: usize,
    },
}

impl Signal {
    /// A constant signal.
    pub fn constant(value: f64) -> Self {
        Signal::Constant { value }
    }

    /// A checked table signal.
    pub fn table(times: Vec<f64>, values: Vec<f64>, interpolation: Interpolation) -> Result<Self, SignalError> {
        let s = Signal::Table {
            times,
            values,
            interpolation,
        };
        s.validate()?;
        Ok(s)
    }

    /// A ramp from `y0` at `t0` to `y1` at `t1` (linear or smooth).
    pub fn ramp(t0: f64, t1: f64, y0: f64, y1: f64, interpolation: Interpolation) -> Result<Self, SignalError> {
        Self::table(vec![t0, t1], vec![y0, y1], interpolation)
    }

    /// Checks a table for consistency.
    pub fn validate(&self) -> Result<(), SignalError> {
        match self {
            Signal::Constant { value } => {
                if value.is_finite() {
                    Ok(())
                } else {
                    Err(SignalError::NotFinite { index: 0 })
                }
            }
            Signal::Table { times, values, .. } => {
                if times.is_empty() {
                    return Err(SignalError::Empty);
                }
                if times.len() != values.len() {
                    return Err(SignalError::LengthMismatch {
                        times: times.len(),
                        values: values.len(),
                    });
                }
                for i in 0..times.len() {
                    if !times[i].is_finite() || !values[i].is_finite() {
                        return Err(SignalError::NotFinite { index: i });
                    }
                    if i > 0 && times[i] <= times[i - 1] {
                        return Err(SignalError::NotIncreasing { index: i });
                    }
                }
                Ok(())
            }
        }
    }

    /// Value and time derivative at `t`.
    pub fn value_and_rate(&self, t: f64) -> (f64, f64) {
        match self {
            Signal::Constant { value } => (*value, 0.0),
            Signal::Table {
                times,
                values,
                interpolation,
            } => {
                let n = times.len();
                if t <= times[0] {
                    return (values[0], 0.0);
                }
                if t >= times[n - 1] {
                    return (values[n - 1], 0.0);
                }
                // index of the segment [times[i], times[i+1]) holding t
                let i = times.partition_point(|&ti| ti <= t) - 1;
                let (t0, t1) = (times[i], times[i + 1]);
                let (y0, y1) = (values[i], values[i + 1]);
                let dt = t1 - t0;
                let s = (t - t0) / dt;
                match interpolation {
                    Interpolation::Step => (y0, 0.0),
                    Interpolation::Linear => (y0 + (y1 - y0) * s, (y1 - y0) / dt),
                    Interpolation::Smoothstep => {
                        let h = s * s * (3.0 - 2.0 * s);
                        let dh = 6.0 * s * (1.0 - s) / dt;
                        (y0 + (y1 - y0) * h, (y1 - y0) * dh)
                    }
                }
            }
        }
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.value_and_rate(t).0
    }

    /// Times where the signal or its slope jumps: the integrator lands on them.
    /// A linear table's point between two segments of the same slope (and a
    /// step table's point that repeats the value) is not one: sampled
    /// telemetry on a straight or flat stretch does not cut the steps.
    /// Smoothstep tables break at every point (the curvature jumps).
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Signal::Constant { .. } => Vec::new(),
            Signal::Table {
                times,
                values,
                interpolation,
            } => {
                let n = times.len();
                // slope of segment k (k = 0 before the table, n after it: held ends)
                let slope = |k: usize| {
                    if k == 0 || k >= n {
                        0.0
                    } else {
                        (values[k] - values[k - 1]) / (times[k] - times[k - 1])
                    }
                };
                (0..n)
                    .filter(|&i| match interpolation {
                        Interpolation::Smoothstep => true,
                        Interpolation::Step => i == 0 || values[i] != values[i - 1],
                        Interpolation::Linear => {
                            let (before, after) = (slope(i), slope(i + 1));
                            (after - before).abs() > 1e-12 * (before.abs() + after.abs())
                        }
                    })
                    .map(|i| times[i])
                    .collect()
            }
        }
    }
}

/// All signals of a model.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Signals {
    signals: Vec<(String, Signal)>,
}

impl Signals {
    /// No signals.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a named signal.
    pub fn add(&mut self, name: impl Into<String>, signal: Signal) -> SignalId {
        self.signals.push((name.into(), signal));
        SignalId(self.signals.len() - 1)
    }

    /// Replaces a signal (e.g. a scenario swapped for telemetry).
    pub fn set(&mut self, id: SignalId, signal: Signal) {
        self.signals[id.0].1 = signal;
    }

    /// Looks a signal up by name.
    pub fn find(&self, name: &str) -> Option<SignalId> {
        self.signals.iter().position(|(n, _)| n == name).map(SignalId)
    }

    /// The signal with this id.
    pub fn get(&self, id: SignalId) -> &Signal {
        &self.signals[id.0].1
    }

    /// Name of a signal.
    pub fn name(&self, id: SignalId) -> &str {
        &self.signals[id.0].0
    }

    /// Value at time `t`.
    pub fn value(&self, id: SignalId, t: f64) -> f64 {
        self.signals[id.0].1.value(t)
    }

    /// Value and rate at time `t`.
    pub fn value_and_rate(&self, id: SignalId, t: f64) -> (f64, f64) {
        self.signals[id.0].1.value_and_rate(t)
    }

    /// Number of signals.
    pub fn len(&self) -> usize {
        self.signals.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.signals.is_empty()
    }

    /// Sorted, de-duplicated breakpoints of all signals.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b: Vec<f64> = self.signals.iter().flat_map(|(_, s)| s.breakpoints()).collect();
        b.sort_by(f64::total_cmp);
        b.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * (1.0 + b.abs()));
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled ramp (flat, rising, flat) breaks only where its slope
    /// changes; a step table where its value changes; smoothstep at every point.
    #[test]
    fn breakpoints_are_the_slope_jumps() {
        let t = vec![0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
        let y = vec![0.0, 0.0, 1.0, 2.0, 2.0, 2.0];
        let linear = Signal::table(t.clone(), y.clone(), Interpolation::Linear).unwrap();
        assert_eq!(linear.breakpoints(), vec![0.1, 0.3]);
        let step = Signal::table(t.clone(), y.clone(), Interpolation::Step).unwrap();
        assert_eq!(step.breakpoints(), vec![0.0, 0.2, 0.3]);
        let smooth = Signal::table(t.clone(), y, Interpolation::Smoothstep).unwrap();
        assert_eq!(smooth.breakpoints(), t);
    }

    #[test]
    fn smoothstep_ramp_has_zero_slope_at_ends_and_half_value_at_middle() {
        let s = Signal::ramp(1.0, 3.0, 0.0, 2.0, Interpolation::Smoothstep).unwrap();
        assert_eq!(s.value(0.0), 0.0);
        assert_eq!(s.value(4.0), 2.0);
        assert!((s.value(2.0) - 1.0).abs() < 1e-15);
        let (_, r0) = s.value_and_rate(1.0 + 1e-12);
        assert!(r0.abs() < 1e-9);
        // the rate is the derivative of the value
        let h = 1e-6;
        let (_, r) = s.value_and_rate(1.7);
        let fd = (s.value(1.7 + h) - s.value(1.7 - h)) / (2.0 * h);
        assert!((r - fd).abs() < 1e-8);
    }

    #[test]
    fn linear_and_step_tables_interpolate_between_points() {
        let l = Signal::table(vec![0.0, 1.0, 2.0], vec![0.0, 10.0, 0.0], Interpolation::Linear).unwrap();
        assert!((l.value(0.25) - 2.5).abs() < 1e-12);
        assert!((l.value(1.5) - 5.0).abs() < 1e-12);
        let s = Signal::table(vec![0.0, 1.0], vec![3.0, 4.0], Interpolation::Step).unwrap();
        assert_eq!(s.value(0.999), 3.0);
        assert_eq!(s.value(1.0), 4.0);
    }

    #[test]
    fn bad_tables_are_rejected() {
        assert_eq!(
            Signal::table(vec![], vec![], Interpolation::Linear),
            Err(SignalError::Empty)
        );
        assert_eq!(
            Signal::table(vec![0.0, 0.0], vec![1.0, 2.0], Interpolation::Linear),
            Err(SignalError::NotIncreasing { index: 1 })
        );
        assert_eq!(
            Signal::table(vec![0.0], vec![1.0, 2.0], Interpolation::Linear),
            Err(SignalError::LengthMismatch { times: 1, values: 2 })
        );
    }
}
