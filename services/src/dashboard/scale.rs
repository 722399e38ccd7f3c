//! Linear scales from data values to SVG coordinates, and "nice" axis ticks
//! (steps of 1, 2 or 5 times a power of ten).

/// The smallest and largest finite value of a set of numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extent {
    pub min: f64,
    pub max: f64,
}

impl Extent {
    /// The extent of the finite values, or `None` when there are none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Extent> {
        values.into_iter().filter(|v| v.is_finite()).fold(None, |extent, v| {
            Some(match extent {
                None => Extent { min: v, max: v },
                Some(e) => Extent {
                    min: e.min.min(v),
                    max: e.max.max(v),
                },
            })
        })
    }

    /// The union of two optional extents.
    pub fn union(a: Option<Extent>, b: Option<Extent>) -> Option<Extent> {
        match (a, b) {
            (Some(a), Some(b)) => Some(Extent {
                min: a.min.min(b.min),
                max: a.max.max(b.max),
            }),
            (a, None) => a,
            (None, b) => b,
        }
    }

    /// This extent widened to include `value` (a zero baseline, for example).
    pub fn including(self, value: f64) -> Extent {
        Extent {
            min: self.min.min(value),
            max: self.max.max(value),
        }
    }

    /// A non-degenerate extent: a single value `v` becomes `v ± max(|v|/2, 1)`
    /// so a constant series is drawn across the middle of the plot.
    pub fn widened_if_flat(self) -> Extent {
        if self.max > self.min {
            self
        } else {
            let half = (self.min.abs() * 0.5).max(1.0);
            Extent {
                min: self.min - half,
                max: self.max + half,
            }
        }
    }
}

/// Maps the domain `[d0, d1]` linearly onto the range `[r0, r1]`: `d0 -> r0`
/// and `d1 -> r1` exactly (the extremes of the data land on the plot edges).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearScale {
    domain: Extent,
    r0: f64,
    r1: f64,
}

impl LinearScale {
    /// A scale over a non-degenerate domain (see [`Extent::widened_if_flat`]).
    pub fn new(domain: Extent, r0: f64, r1: f64) -> LinearScale {
        LinearScale {
            domain: domain.widened_if_flat(),
            r0,
            r1,
        }
    }

    /// The domain after widening.
    pub fn domain(&self) -> Extent {
        self.domain
    }

    /// The coordinate of a value.
    pub fn map(&self, value: f64) -> f64 {
        let t = (value - self.domain.min) / (self.domain.max - self.domain.min);
        self.r0 + t * (self.r1 - self.r0)
    }

    /// Tick values inside the domain, about `target` of them, on a 1-2-5 step;
    /// returns (ticks, step).
    pub fn ticks(&self, target: usize) -> (Vec<f64>, f64) {
        let Extent { min, max } = self.domain;
        let step = nice_step((max - min) / target.max(1) as f64);
        let first = (min / step).ceil() as i64;
        let last = (max / step).floor() as i64;
        let ticks = (first..=last).map(|k| k as f64 * step).collect();
        (ticks, step)
    }
}

/// The 1, 2 or 5 times a power of ten nearest above `raw`.
pub fn nice_step(raw: f64) -> f64 {
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let power = 10f64.powf(raw.log10().floor());
    let fraction = raw / power;
    let nice = if fraction <= 1.0 {
        1.0
    } else if fraction <= 2.0 {
        2.0
    } else if fraction <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * power
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The domain ends map exactly onto the range ends; the middle onto the middle.
    #[test]
    fn linear_scale_maps_domain_ends_to_range_ends_exactly() {
        let s = LinearScale::new(Extent { min: -3.7, max: 12.9 }, 64.0, 624.0);
        assert_eq!(s.map(-3.7), 64.0);
        assert_eq!(s.map(12.9), 624.0);
        assert!((s.map(4.6) - 344.0).abs() < 1e-9);
        // An inverted range (SVG y grows downwards).
        let y = LinearScale::new(Extent { min: 0.0, max: 250.0 }, 280.0, 20.0);
        assert_eq!(y.map(0.0), 280.0);
        assert_eq!(y.map(250.0), 20.0);
    }

    /// A flat series gets a finite, non-degenerate domain (no division by zero, no NaN).
    #[test]
    fn flat_domain_is_widened_around_the_value() {
        let s = LinearScale::new(Extent { min: 5.0, max: 5.0 }, 0.0, 100.0);
        assert_eq!(s.domain(), Extent { min: 2.5, max: 7.5 });
        assert_eq!(s.map(5.0), 50.0);
        let z = LinearScale::new(Extent { min: 0.0, max: 0.0 }, 0.0, 100.0);
        assert_eq!(z.map(0.0), 50.0);
    }

    /// Ticks are multiples of a 1-2-5 step within the domain.
    #[test]
    fn ticks_use_one_two_five_steps_inside_the_domain() {
        assert_eq!(nice_step(0.23), 0.5);
        assert_eq!(nice_step(17.0), 20.0);
        assert_eq!(nice_step(1.0), 1.0);
        let s = LinearScale::new(Extent { min: 0.3, max: 9.6 }, 0.0, 1.0);
        let (ticks, step) = s.ticks(5);
        assert_eq!(step, 2.0);
        assert_eq!(ticks, vec![2.0, 4.0, 6.0, 8.0]);
        assert_eq!(
            Extent::of([f64::NAN, 2.0, -1.0, f64::INFINITY]),
            Some(Extent { min: -1.0, max: 2.0 })
        );
        assert_eq!(Extent::of([f64::NAN]), None);
    }
}
