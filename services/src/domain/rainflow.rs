//! The rainflow cycles of a stress history as the API and the dashboard show
//! them (ASTM E1049-85, closed cycles plus the residue as half cycles, with
//! the service's hysteresis gate) and their range histogram.

use hydrotwin_core::fatigue::{Bins, Cycle, CycleSink, FatigueError, RainflowCounter, RangeHistogram};

use super::counting::HYSTERESIS_MPA;

/// Every cycle of a stress history (MPa), residue included.
pub fn cycles_of(stress_mpa: &[f64]) -> Result<Vec<Cycle>, FatigueError> {
    let mut counter = RainflowCounter::new(HYSTERESIS_MPA)?;
    let mut cycles = Vec::new();
    counter.feed_transactional(stress_mpa, &mut cycles)?;
    counter.residue_cycles(&mut |c: &Cycle| cycles.push(*c));
    Ok(cycles)
}

/// Upper edge of the range bins: just above the largest range (1 MPa without cycles).
pub fn range_top(cycles: &[Cycle]) -> f64 {
    let max_range = cycles.iter().map(|c| c.range).fold(0.0, f64::max);
    if max_range > 0.0 { max_range * (1.0 + 1e-9) } else { 1.0 }
}

/// The cycles in `n` uniform range bins from 0 to [`range_top`].
pub fn range_histogram(cycles: &[Cycle], n: usize) -> Result<RangeHistogram, FatigueError> {
    let mut histogram = RangeHistogram::new(Bins::uniform(0.0, range_top(cycles), n)?);
    for c in cycles {
        histogram.cycle(c);
    }
    Ok(histogram)
}
