//! How this service counts a hot spot's stress: every reversal (no
//! hysteresis gate), the reference line behind EN 13001-3-1's stress
//! history parameter, and the damage slope and payload uncertainty of a
//! duty cycle that the life band is built from (`core::fatigue::band`).

use hydrotwin_core::fatigue::band::{damage_slope, payload_stress_uncertainty};
use hydrotwin_core::fatigue::{DamageModel, FatigueAccumulator, FatigueError, MeanStress, SnCurve, SnSegment};

use super::summary::RunSummary;

/// Rainflow hysteresis gate, MPa (0: every reversal counts).
pub const HYSTERESIS_MPA: f64 = 0.0;

/// Relative step of the stress scale at which the damage slope of a duty
/// cycle is taken (central difference, `core::fatigue::band::damage_slope`).
pub const DAMAGE_SLOPE_STEP: f64 = 0.02;

/// The one-slope reference line N = dS^-m (log10 a = 0) of `curve`'s first
/// slope m: its Miner damage is sum n dS^m, the sum behind EN 13001-3-1's s_m.
pub fn reference_curve(curve: &SnCurve) -> Result<SnCurve, FatigueError> {
    let m = curve.first_slope();
    SnCurve::from_segments(
        &format!("reference:m={m}"),
        vec![SnSegment {
            slope: m,
            log10_a: 0.0,
            end_cycles: f64::INFINITY,
        }],
        None,
    )
}

/// Damage of `mpa` counted alone on `curve` with every range scaled by `scale`.
fn damage_at_scale(curve: &SnCurve, mpa: &[f64], scale: f64) -> Result<f64, FatigueError> {
    let model = DamageModel::new(curve.clone(), scale, 1.0, None, MeanStress::None)?;
    let mut acc = FatigueAccumulator::new(model, HYSTERESIS_MPA)?;
    acc.feed(mpa)?;
    Ok(acc.report()?.damage())
}

/// The damage slope d ln D / d ln S of a duty cycle's stress `mpa` on
/// `curve` (counted alone); a history whose damaging cycles all sit just
/// above a cut-off takes the curve's steepest slope.
pub fn duty_cycle_damage_slope(curve: &SnCurve, mpa: &[f64]) -> Result<Option<f64>, FatigueError> {
    let h = DAMAGE_SLOPE_STEP;
    let slope = damage_slope(
        damage_at_scale(curve, mpa, 1.0 / (1.0 + h))?,
        damage_at_scale(curve, mpa, 1.0 + h)?,
        h,
    )?;
    let steepest = curve.segments.iter().map(|s| s.slope).fold(0.0, f64::max);
    Ok(slope.map(|m| if m.is_finite() { m } else { steepest }))
}

/// Relative standard uncertainty of a run's stress scale from its payloads:
/// the largest over its estimated payloads of
/// `core::fatigue::band::payload_stress_uncertainty`; 0 for payloads from a
/// load cell or the machine file (no estimation error), `None` without a slope.
pub fn run_stress_uncertainty(summary: &RunSummary, slope: Option<f64>) -> Result<Option<f64>, FatigueError> {
    let Some(slope) = slope else { return Ok(None) };
    let mut u: f64 = 0.0;
    for p in summary.payloads.iter().filter(|p| p.source == "estimated") {
        let lifts: Vec<(f64, f64)> = p
            .lifts
            .iter()
            .map(|l| (l.mass_kg, l.standard_error_kg.unwrap_or(0.0)))
            .collect();
        u = u.max(payload_stress_uncertainty(&lifts, slope)?);
    }
    Ok(Some(u))
}
