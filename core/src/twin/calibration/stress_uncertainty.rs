//! The uncertainty a calibration leaves in each hot spot's stresses: the
//! relative standard uncertainty of the stress scale (the `u_cal` of the
//! life band, docs/life.md section 2), propagated linearly from the
//! estimates' covariance (GUM, JCGM 100:2008, eq. 13):
//!
//! ```text
//! u^2 = sum_jk d_j rho_jk d_k,   d_k = ln s(theta + sigma_k e_k) - ln s(theta)
//! ```
//!
//! where `s` is the standard deviation of the hot spot's stress over a duty
//! cycle (the stress scale: every range scales with it), `sigma_k` the
//! parameter's standard error and `rho` the correlations. `d_k` is a
//! one-sided difference over one standard error, i.e. the sensitivity times
//! sigma_k to first order; one run per parameter, payloads estimated as in
//! every run (a sensor offset moves the stresses through them).

use crate::machine::Machine;
use crate::machine::calibration::set;

use super::super::duty_cycle::DutyCycle;
use super::super::error::RunError;
use super::super::options::RunOptions;
use super::super::run::run;
use super::Calibration;

/// `sqrt(d^T rho d)`: the standard uncertainty of a sum of correlated
/// contributions `d` (each one standard deviation's effect) with
/// correlations `rho`; a negative round-off of the square is zero.
pub fn propagate(d: &[f64], rho: &[Vec<f64>]) -> f64 {
    let mut u2 = 0.0;
    for (j, dj) in d.iter().enumerate() {
        for (k, dk) in d.iter().enumerate() {
            u2 += dj * rho[j][k] * dk;
        }
    }
    u2.max(0.0).sqrt()
}

/// Standard deviation of a series.
fn scale(stress_pa: &[f64]) -> f64 {
    let n = stress_pa.len().max(1) as f64;
    let mean = stress_pa.iter().sum::<f64>() / n;
    (stress_pa.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// `(hot spot, relative standard uncertainty of its stress scale)` that
/// `calibration` leaves, over `duty`: one run of the calibrated file and
/// one per parameter moved by its standard error.
pub fn stress_scale_uncertainty(calibration: &Calibration, duty: &DutyCycle) -> Result<Vec<(String, f64)>, RunError> {
    let scales = |description| -> Result<Vec<(String, f64)>, RunError> {
        let mut machine = Machine::build(description).map_err(|e| RunError::Machine {
            machine: calibration.description.name.clone(),
            message: e.to_string(),
        })?;
        let out = run(&mut machine, Some(duty), &RunOptions::default(), &mut |_| {})?;
        Ok(out
            .hot_spots
            .iter()
            .map(|h| (h.name.clone(), scale(&h.stress_pa)))
            .collect())
    };
    let mut bare = calibration.description.clone();
    bare.calibration = Default::default();
    let at = scales(bare.clone())?;
    let mut d = vec![vec![0.0; calibration.parameters.len()]; at.len()];
    for (k, p) in calibration.parameters.iter().enumerate() {
        if !(p.standard_error > 0.0 && p.standard_error.is_finite()) {
            continue;
        }
        let moved = set(&bare, &p.path, p.estimate + p.standard_error).map_err(|e| RunError::Machine {
            machine: bare.name.clone(),
            message: e.to_string(),
        })?;
        for (h, (_, s)) in scales(moved)?.iter().enumerate() {
            if at[h].1 > 0.0 && *s > 0.0 {
                d[h][k] = (s / at[h].1).ln();
            }
        }
    }
    Ok(at
        .iter()
        .zip(&d)
        .map(|((name, _), dh)| (name.clone(), propagate(dh, &calibration.correlations)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand calculation: two contributions of 3 % and 4 %: uncorrelated
    /// 5 %, fully correlated 7 %, fully anti-correlated 1 %, and at
    /// rho = 0.5, sqrt(9 + 16 + 2 * 0.5 * 12) = sqrt(37) %.
    #[test]
    fn correlated_contributions_add_as_the_gum_says() {
        let d = [0.03, 0.04];
        let rho = |r: f64| vec![vec![1.0, r], vec![r, 1.0]];
        assert!((propagate(&d, &rho(0.0)) - 0.05).abs() < 1e-15);
        assert!((propagate(&d, &rho(1.0)) - 0.07).abs() < 1e-15);
        assert!((propagate(&d, &rho(-1.0)) - 0.01).abs() < 1e-15);
        assert!((propagate(&d, &rho(0.5)) - 37f64.sqrt() * 1e-2).abs() < 1e-15);
    }
}
