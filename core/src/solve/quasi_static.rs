//! Balance at a known motion: `R(u, v, a, t) = 0` solved for `u` with the
//! rates `v` and `a` held (d'Alembert: the inertial and damping forces of
//! a prescribed motion act as loads on the configuration). With zero rates
//! this is the static balance of [`super::solve_static`] at one level,
//! without its continuation: each level starts from the `u` the caller
//! gives, which must be close (the static solution of the same level).

use crate::model::{Coefficients, Model};

use super::error::SolveError;
use super::initial::check_state;
use super::newton::{Newton, NewtonOptions};
use super::report::SolveReport;
use super::state::State;

/// Solves every level of `levels` in place (its `u` is the start and
/// becomes the solution; `t`, `v` and `a` are kept).
pub fn solve_at_rates(model: &Model, levels: &mut [State], options: &NewtonOptions) -> Result<SolveReport, SolveError> {
    let mut report = SolveReport::default();
    let Some(first) = levels.first() else {
        return Ok(report);
    };
    check_state(model, first)?;
    let n = model.len();
    let mut newton = Newton::new(model)?;
    let coefficients = Coefficients::uniform(n, 1.0, 0.0, 0.0);
    for level in levels.iter_mut() {
        if level.len() != n {
            return Err(SolveError::InvalidInput(format!(
                "level at t = {} has {} unknowns, the model {n}",
                level.t,
                level.len()
            )));
        }
        newton.invalidate();
        let t = level.t;
        let State { u, v, a, .. } = level;
        let result = newton.solve(model, t, [u, v, a], &coefficients, options, &mut report);
        match result {
            Ok(_) if u.iter().all(|x| x.is_finite()) => report.steps += 1,
            Ok(_) => {
                return Err(SolveError::NotFinite {
                    time: t,
                    unknown: String::from("(solution)"),
                });
            }
            Err(f) => return Err(f.into_error(model, t)),
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Signal;
    use crate::solve::test_models::oscillator;
    use crate::solve::{StaticOptions, solve_static};

    /// `m a + c v + k u = f` at held rates: `u = (f - m a - c v) / k`
    /// exactly (the oscillator is linear), from a start far off; at zero
    /// rates the static solution of [`solve_static`].
    #[test]
    fn the_oscillator_balances_its_inertia_and_damping_as_loads() {
        let (m, c, k, f) = (2.0, 5.0, 100.0, 50.0);
        let model = oscillator(m, c, k, Some(Signal::constant(f)));
        let rates = [(0.0, 0.0), (0.3, 2.0), (-1.0, -7.5)];
        let mut levels: Vec<State> = rates
            .iter()
            .map(|&(v, a)| State {
                t: 0.0,
                u: vec![3.0],
                v: vec![v],
                a: vec![a],
            })
            .collect();
        let report = solve_at_rates(&model, &mut levels, &NewtonOptions::default()).unwrap();
        assert_eq!(report.steps, 3);
        for (level, &(v, a)) in levels.iter().zip(&rates) {
            let expected = (f - m * a - c * v) / k;
            assert!((level.u[0] - expected).abs() < 1e-9, "{level:?} vs {expected}");
            assert_eq!((level.v[0], level.a[0]), (v, a), "rates are held");
        }
        let statics = solve_static(
            &model,
            &State::at_rest(0.0, vec![3.0]),
            &[],
            &StaticOptions::default(),
            |_| {},
        )
        .unwrap();
        assert!((statics.state.u[0] - levels[0].u[0]).abs() < 1e-12);
    }
}
