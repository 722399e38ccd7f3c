//! The rates of a motion known at knots: the velocity and acceleration of
//! the structure's second-order unknowns from its configurations at the
//! knot times, by the three-point (parabola) differences
//!
//! ```text
//! d0 = (u_k - u_{k-1}) / h0,   d1 = (u_{k+1} - u_k) / h1
//! v_k = (h1 d0 + h0 d1) / (h0 + h1),   a_k = 2 (d1 - d0) / (h0 + h1)
//! ```
//!
//! (exact for a quadratic in time). The end knots take the one-sided
//! difference for `v` and no acceleration (a parabola needs a neighbour
//! on each side; a duty cycle mostly starts and ends at rest). The other unknowns
//! (pressures, algebraic rows) and the prescribed ones keep zero rates.

use crate::model::{Model, Order};
use crate::solve::State;

/// States at `times` with the configurations `configurations` and the
/// rates of the parabola through each knot and its neighbours.
pub(super) fn states_with_rates(model: &Model, times: &[f64], configurations: &[Vec<f64>]) -> Vec<State> {
    let n = model.len();
    let moving: Vec<usize> = (0..n)
        .filter(|&i| model.unknowns.specs()[i].order == Order::Second && !model.is_prescribed(i))
        .collect();
    let k_max = times.len().saturating_sub(1);
    let slope = |k: usize, i: usize| (configurations[k + 1][i] - configurations[k][i]) / (times[k + 1] - times[k]);
    let mut states: Vec<State> = times
        .iter()
        .zip(configurations)
        .map(|(&t, u)| State::at_rest(t, u.clone()))
        .collect();
    if k_max == 0 {
        return states;
    }
    for k in 0..=k_max {
        for &i in &moving {
            let v = if k == 0 {
                slope(0, i)
            } else if k == k_max {
                slope(k_max - 1, i)
            } else {
                let (h0, h1) = (times[k] - times[k - 1], times[k + 1] - times[k]);
                (h1 * slope(k - 1, i) + h0 * slope(k, i)) / (h0 + h1)
            };
            states[k].v[i] = v;
        }
    }
    if k_max >= 2 {
        for k in 1..k_max {
            for &i in &moving {
                let h = times[k + 1] - times[k - 1];
                states[k].a[i] = 2.0 * (slope(k, i) - slope(k - 1, i)) / h;
            }
        }
    }
    states
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::test_models::oscillator;

    /// `u = 1 + 2 t - 3 t^2` at uneven knots: `v = 2 - 6 t` and `a = -6`
    /// at the inner knots exactly; the ends take the one-sided slope and
    /// their neighbour's acceleration.
    #[test]
    fn a_quadratic_motion_has_its_exact_rates_inside() {
        let model = oscillator(1.0, 0.0, 1.0, None);
        let times = [0.0, 0.1, 0.25, 0.3, 0.5];
        let u = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t;
        let configurations: Vec<Vec<f64>> = times.iter().map(|&t| vec![u(t)]).collect();
        let states = states_with_rates(&model, &times, &configurations);
        for s in &states[1..4] {
            assert!((s.v[0] - (2.0 - 6.0 * s.t)).abs() < 1e-12, "{s:?}");
            assert!((s.a[0] + 6.0).abs() < 1e-9, "{s:?}");
            assert_eq!(s.u[0], u(s.t));
        }
        assert!((states[0].v[0] - (u(0.1) - u(0.0)) / 0.1).abs() < 1e-12);
        assert_eq!((states[0].a[0], states[4].a[0]), (0.0, 0.0));
    }
}
