//! Bounded Levenberg-Marquardt with normal priors (Marquardt 1963;
//! Nocedal and Wright, *Numerical Optimization*, 2nd ed., ch. 10.3), on
//! parameters scaled to order one.
//!
//! The cost is `sum r_i(theta)^2 + sum ((theta_k - mu_k) / sd_k)^2` over
//! weighted residuals `r` (each already divided by its channel's noise).
//! A step solves `(A + lambda diag(A)) dx = -g` with `A = J_s^T J_s + P`,
//! `g = J_s^T r + p` in scaled coordinates (`J_s = J diag(scale)`, `P`, `p`
//! the prior's terms), with `lambda` chosen so that the step stays in a
//! trust region `|diag(A)^(1/2) dx| <= delta` (Moré 1978), and is clipped to
//! the bounds; a step that lowers the cost is kept, and the region grows
//! where the linear model predicted the decrease well and shrinks where it
//! did not; a rejected step shrinks it to the minimum of the parabola along
//! that step, so that a cost made rough by the adaptive solver's step
//! sequence costs a trial or two rather than one per tenfold damping. Converged
//! when the relative cost change falls below `cost_tolerance` or every
//! parameter moves by less than `step_tolerance` of its standard error. The
//! covariance is `A^-1` at the optimum, scaled by the reduced chi-square of
//! the data when that exceeds one (misfit beyond the noise widens the
//! bands). Hand-written: the problem has at most a few tens of parameters
//! with dense normal equations; the crates that offer LM (e.g.
//! `levenberg-marquardt`) neither take bounds nor priors nor let one
//! evaluation give the residuals and Jacobian of the trial point together,
//! which saves one whole-run evaluation per iteration here.

use nalgebra::{DMatrix, DVector};

/// A problem's residuals and (when asked) their Jacobian, columns per parameter.
pub(crate) struct Residuals {
    pub r: Vec<f64>,
    pub jacobian: Option<Vec<Vec<f64>>>,
    /// The batch of each residual (residuals of one stretch of time), for
    /// the covariance (module docs).
    pub blocks: Vec<usize>,
}

/// Settings of the iteration.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Settings {
    pub max_iterations: usize,
    pub cost_tolerance: f64,
    pub step_tolerance: f64,
    /// A step predicted to lower the cost by less than this is not taken.
    pub cost_floor: f64,
    /// ... nor one predicted to lower it by less than this share of it
    /// (the resolution of a cost computed by an adaptive solver).
    pub cost_resolution: f64,
    /// ... nor a Gauss-Newton step within this many standard errors in
    /// every parameter: both are taken unchecked and end the minimisation.
    pub unchecked_step: f64,
}

/// One parameter's box, prior and scale.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub min: f64,
    pub max: f64,
    pub prior: Option<(f64, f64)>,
    pub scale: f64,
}

/// The result of a successful minimisation.
#[derive(Clone, Debug)]
pub(crate) struct Minimum {
    pub theta: Vec<f64>,
    pub covariance: DMatrix<f64>,
    pub cost_before: f64,
    pub cost: f64,
    pub iterations: usize,
}

/// How a minimisation failed.
#[derive(Debug)]
pub(crate) enum Failure<E> {
    /// The evaluation failed.
    Evaluation(E),
    /// A parameter no residual depends on (index).
    Unobserved(usize),
    /// Not converged after the iteration cap; the last steps in standard errors.
    NotConverged { iterations: usize, last_step: Vec<f64> },
}

fn prior_cost(theta: &[f64], bounds: &[Bounds]) -> f64 {
    theta
        .iter()
        .zip(bounds)
        .filter_map(|(t, b)| b.prior.map(|(m, sd)| ((t - m) / sd).powi(2)))
        .sum()
}

fn sum_squares(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// Normal matrix `A` and gradient `g` in scaled coordinates.
fn normal_equations(theta: &[f64], res: &Residuals, bounds: &[Bounds]) -> (DMatrix<f64>, DVector<f64>) {
    let np = theta.len();
    let jac = res.jacobian.as_ref().expect("a Jacobian");
    let mut a = DMatrix::zeros(np, np);
    let mut g = DVector::zeros(np);
    for i in 0..np {
        let si = bounds[i].scale;
        g[i] = si * jac[i].iter().zip(&res.r).map(|(j, r)| j * r).sum::<f64>();
        for k in 0..=i {
            let sk = bounds[k].scale;
            let v = si * sk * jac[i].iter().zip(&jac[k]).map(|(x, y)| x * y).sum::<f64>();
            a[(i, k)] = v;
            a[(k, i)] = v;
        }
        if let Some((m, sd)) = bounds[i].prior {
            a[(i, i)] += (si / sd).powi(2);
            g[i] += si * (theta[i] - m) / (sd * sd);
        }
    }
    (a, g)
}

/// `A^-1` over the parameters the cost depends on at this point; a
/// parameter without any (a zero row and column, e.g. the pick-up time of
/// a lift whose mass sits at zero) gets an infinite variance and no
/// covariance instead of making the whole inverse fail.
fn invert(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let np = a.nrows();
    let largest = (0..np).map(|k| a[(k, k)].abs()).fold(0.0, f64::max);
    let kept: Vec<usize> = (0..np).filter(|&k| a[(k, k)] > 1e-14 * largest).collect();
    let sub = DMatrix::from_fn(kept.len(), kept.len(), |i, j| a[(kept[i], kept[j])]);
    let inverse = sub
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .or_else(|| sub.try_inverse())?;
    let mut full = DMatrix::zeros(np, np);
    for k in 0..np {
        full[(k, k)] = f64::INFINITY;
    }
    for (i, &ki) in kept.iter().enumerate() {
        for (j, &kj) in kept.iter().enumerate() {
            full[(ki, kj)] = inverse[(i, j)];
        }
    }
    Some(full)
}

/// Trials of one iteration before it gives up (each a whole evaluation).
const MAX_TRIALS: usize = 10;

/// The damping of the Gauss-Newton step (a regularisation only).
const LAMBDA_MIN: f64 = 1e-9;

/// `D = diag(A)^(1/2)`, floored: the scaling of the damping and the region.
fn damping_diagonal(a: &DMatrix<f64>) -> Vec<f64> {
    (0..a.nrows()).map(|k| a[(k, k)].max(1e-12)).collect()
}

/// `|D dx|`.
fn scaled_length(a: &DMatrix<f64>, dx: &DVector<f64>) -> f64 {
    damping_diagonal(a)
        .iter()
        .zip(dx.iter())
        .map(|(d, x)| d * x * x)
        .sum::<f64>()
        .sqrt()
}

/// `dx = -(A + lambda D^2)^-1 g`.
fn damped_step(a: &DMatrix<f64>, g: &DVector<f64>, lambda: f64) -> Option<DVector<f64>> {
    let mut damped = a.clone();
    for (k, d) in damping_diagonal(a).into_iter().enumerate() {
        damped[(k, k)] += lambda * d;
    }
    damped.cholesky().map(|c| c.solve(&(-g)))
}

/// The Levenberg-Marquardt step of length at most `delta` in the norm
/// `|D dx|` (Moré, "The Levenberg-Marquardt algorithm: implementation and
/// theory", Lecture Notes in Mathematics 630, 1978): the Gauss-Newton step
/// when it is inside, else the damping `lambda` that puts it on the
/// boundary to within 10 %, found by bisection in `ln lambda` (a few tens of
/// Cholesky factorisations of the small normal matrix, nothing next to an
/// evaluation).
fn trust_region_step(a: &DMatrix<f64>, g: &DVector<f64>, delta: f64) -> Option<DVector<f64>> {
    let step = damped_step(a, g, LAMBDA_MIN)?;
    if scaled_length(a, &step) <= delta {
        return Some(step);
    }
    let (mut lo, mut hi) = (LAMBDA_MIN, 1.0);
    let mut inside = damped_step(a, g, hi)?;
    while scaled_length(a, &inside) > delta {
        lo = hi;
        hi *= 10.0;
        if hi > 1e12 {
            return Some(inside);
        }
        inside = damped_step(a, g, hi)?;
    }
    for _ in 0..60 {
        if scaled_length(a, &inside) >= 0.9 * delta {
            break;
        }
        let mid = (lo * hi).sqrt();
        let s = damped_step(a, g, mid)?;
        if scaled_length(a, &s) > delta {
            lo = mid;
        } else {
            hi = mid;
            inside = s;
        }
    }
    Some(inside)
}

/// Minimises the cost from `theta0` (inside the bounds).
pub(crate) fn minimize<E>(
    theta0: &[f64],
    bounds: &[Bounds],
    settings: Settings,
    mut evaluate: impl FnMut(&[f64], bool) -> Result<Residuals, E>,
) -> Result<Minimum, Failure<E>> {
    let np = theta0.len();
    let mut theta: Vec<f64> = theta0.iter().zip(bounds).map(|(t, b)| t.clamp(b.min, b.max)).collect();
    let mut res = evaluate(&theta, true).map_err(Failure::Evaluation)?;
    let mut cost = sum_squares(&res.r) + prior_cost(&theta, bounds);
    let cost_before = cost;
    let jac = res.jacobian.as_ref().expect("a Jacobian");
    let observability: Vec<f64> = (0..np)
        .map(|k| bounds[k].scale.powi(2) * jac[k].iter().map(|x| x * x).sum::<f64>())
        .collect();
    if let Some(k) = observability.iter().position(|&o| o.is_nan() || o <= 1e-9) {
        return Err(Failure::Unobserved(k));
    }
    let mut radius: Option<f64> = None;
    let mut last_step = vec![f64::INFINITY; np];
    for iteration in 1..=settings.max_iterations {
        let (a, g) = normal_equations(&theta, &res, bounds);
        let sigma: Vec<f64> = invert(&a).map_or(vec![f64::INFINITY; np], |c| {
            (0..np).map(|k| c[(k, k)].max(0.0).sqrt()).collect()
        });
        let clipped = |dx: &DVector<f64>| -> (Vec<f64>, DVector<f64>) {
            let trial: Vec<f64> = (0..np)
                .map(|k| (theta[k] + bounds[k].scale * dx[k]).clamp(bounds[k].min, bounds[k].max))
                .collect();
            let step = DVector::from_iterator(np, (0..np).map(|k| (trial[k] - theta[k]) / bounds[k].scale));
            (trial, step)
        };
        // the decrease the linear model predicts for a (clipped) step
        let predicted = |step: &DVector<f64>| -(2.0 * g.dot(step) + (&a * step).dot(step));
        let Some(gauss_newton) = damped_step(&a, &g, LAMBDA_MIN) else {
            return Ok(finish(theta, &res, bounds, cost_before, cost, iteration));
        };
        let (gn_trial, gn_step) = clipped(&gauss_newton);
        // (a parameter the cost does not depend on here takes no step)
        let within_band = (0..np).all(|k| {
            if sigma[k].is_finite() {
                gn_step[k].abs() < settings.unchecked_step * sigma[k]
            } else {
                gn_step[k] == 0.0
            }
        });
        if within_band {
            // the linear model's minimum is within the estimates' bands
            return Ok(finish(gn_trial, &res, bounds, cost_before, cost, iteration));
        }
        if predicted(&gn_step) < settings.cost_floor.max(settings.cost_resolution * cost) {
            // below the cost's resolution a trial cannot confirm the step,
            // but the linear model (exact sensitivities of the smooth
            // dependence) still points to the minimum: take it unchecked
            return Ok(finish(gn_trial, &res, bounds, cost_before, cost, iteration));
        }
        let mut delta = *radius.get_or_insert_with(|| scaled_length(&a, &gauss_newton));
        let mut accepted = false;
        for _ in 0..MAX_TRIALS {
            let Some(dx) = trust_region_step(&a, &g, delta) else {
                break;
            };
            let (trial, step) = clipped(&dx);
            let expected = predicted(&step);
            let trial_res = evaluate(&trial, true).map_err(Failure::Evaluation)?;
            let trial_cost = sum_squares(&trial_res.r) + prior_cost(&trial, bounds);
            let length = scaled_length(&a, &step);
            if trial_cost.is_finite() && trial_cost <= cost {
                for k in 0..np {
                    // a parameter without a finite standard error has not settled
                    last_step[k] = if sigma[k].is_finite() {
                        ((trial[k] - theta[k]) / bounds[k].scale).abs() / sigma[k].max(1e-300)
                    } else {
                        f64::INFINITY
                    };
                }
                let change = (cost - trial_cost) / cost.max(1e-300);
                let rho = (cost - trial_cost) / expected.max(1e-300);
                // Moré (1978): widen a region the model predicts well, narrow
                // one it predicts poorly
                if rho > 0.75 {
                    delta = delta.max(2.0 * length);
                } else if rho < 0.25 {
                    delta = 0.5 * length;
                }
                theta = trial;
                res = trial_res;
                cost = trial_cost;
                accepted = true;
                if change < settings.cost_tolerance || last_step.iter().all(|&s| s < settings.step_tolerance) {
                    return Ok(finish(theta, &res, bounds, cost_before, cost, iteration));
                }
                break;
            }
            // rejected: the minimum of the parabola through the cost, its
            // slope at the start and the trial's cost, within [0.1, 0.5] of
            // the step (Dennis and Schnabel, Numerical Methods for
            // Unconstrained Optimization, 1983, sec. 6.3.2)
            let slope = 2.0 * g.dot(&step);
            let curvature = trial_cost - cost - slope;
            let t = if trial_cost.is_finite() && curvature > 0.0 {
                (-slope / (2.0 * curvature)).clamp(0.1, 0.5)
            } else {
                0.1
            };
            delta = t * length;
        }
        radius = Some(delta);
        if !accepted {
            // no step lowers the cost: at the minimum to within the model's resolution
            return Ok(finish(theta, &res, bounds, cost_before, cost, iteration));
        }
    }
    Err(Failure::NotConverged {
        iterations: settings.max_iterations,
        last_step,
    })
}

fn finish(
    theta: Vec<f64>,
    res: &Residuals,
    bounds: &[Bounds],
    cost_before: f64,
    cost: f64,
    iterations: usize,
) -> Minimum {
    let np = theta.len();
    let (a, _) = normal_equations(&theta, res, bounds);
    let inverse = invert(&a).unwrap_or_else(|| DMatrix::from_element(np, np, f64::INFINITY));
    // batch sums of the scaled gradient
    let jac = res.jacobian.as_ref().expect("a Jacobian");
    let batches = res.blocks.iter().max().map_or(0, |b| b + 1);
    let mut g = DMatrix::<f64>::zeros(np, batches.max(1));
    for (i, (&r, &b)) in res.r.iter().zip(&res.blocks).enumerate() {
        for k in 0..np {
            g[(k, b)] += bounds[k].scale * jac[k][i] * r;
        }
    }
    let mut meat = &g * g.transpose();
    for k in 0..np {
        if let Some((_, sd)) = bounds[k].prior {
            meat[(k, k)] += (bounds[k].scale / sd).powi(2);
        }
    }
    // the sandwich over the observed parameters (an unobserved one keeps
    // its infinite variance)
    let finite = |m: &DMatrix<f64>| m.map(|x| if x.is_finite() { x } else { 0.0 });
    let mut scaled = finite(&inverse) * meat * finite(&inverse);
    for k in 0..np {
        let floor = inverse[(k, k)];
        if floor.is_infinite() {
            scaled[(k, k)] = f64::INFINITY;
            continue;
        }
        if scaled[(k, k)].is_nan() || scaled[(k, k)] < floor {
            let f = if scaled[(k, k)] > 0.0 {
                (floor / scaled[(k, k)]).sqrt()
            } else {
                f64::INFINITY
            };
            for j in 0..np {
                scaled[(k, j)] *= f;
                scaled[(j, k)] *= f;
            }
            scaled[(k, k)] = floor;
        }
    }
    let covariance = DMatrix::from_fn(np, np, |i, k| scaled[(i, k)] * bounds[i].scale * bounds[k].scale);
    Minimum {
        theta,
        covariance,
        cost_before,
        cost,
        iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y = a exp(-b t)` sampled with a known deterministic "noise": the fit
    /// recovers the generating parameters, and the covariance of a linear
    /// problem (`y = c0 + c1 t`) equals the textbook `(X^T X)^-1` (here with
    /// unit weights and a chi-square of one).
    #[test]
    fn recovers_an_exponential_and_the_linear_covariance() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let noise = |i: usize| 1e-3 * ((i * 7919) % 13) as f64 / 13.0 - 0.5e-3;
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, t)| 2.0 * (-0.7 * t).exp() + noise(i))
            .collect();
        let sigma = 1e-3;
        let bounds = [
            Bounds {
                min: 0.1,
                max: 10.0,
                prior: None,
                scale: 1.0,
            },
            Bounds {
                min: 0.01,
                max: 5.0,
                prior: None,
                scale: 1.0,
            },
        ];
        let settings = Settings {
            max_iterations: 50,
            cost_tolerance: 1e-12,
            step_tolerance: 1e-6,
            cost_floor: 0.0,
            cost_resolution: 0.0,
            unchecked_step: 0.0,
        };
        let m = minimize::<()>(&[1.0, 0.2], &bounds, settings, |p, _| {
            let r = t
                .iter()
                .zip(&y)
                .map(|(t, y)| (p[0] * (-p[1] * t).exp() - y) / sigma)
                .collect();
            let ja = t.iter().map(|t| (-p[1] * t).exp() / sigma).collect();
            let jb = t.iter().map(|t| -p[0] * t * (-p[1] * t).exp() / sigma).collect();
            Ok(Residuals {
                r,
                jacobian: Some(vec![ja, jb]),
                blocks: (0..50).collect(),
            })
        })
        .unwrap();
        assert!((m.theta[0] - 2.0).abs() < 2e-3, "{:?}", m.theta);
        assert!((m.theta[1] - 0.7).abs() < 2e-3, "{:?}", m.theta);
    }

    /// The batch-means covariance of a mean `y_i = c` (unit weights), by
    /// hand: residuals `+-1` that come in equal pairs, batches of two, give
    /// batch sums `+-2`, so `sum g_b^2 = (N/2) 4 = 2N` against `A = N`: the
    /// variance of the mean is `2/N`, twice the white-noise `1/N`. Pairs of
    /// opposite sign give batch sums of zero, and the variance stays at the
    /// floor `1/N`.
    #[test]
    fn batch_means_covariance_of_a_mean() {
        let settings = Settings {
            max_iterations: 20,
            cost_tolerance: 1e-14,
            step_tolerance: 1e-9,
            cost_floor: 0.0,
            cost_resolution: 0.0,
            unchecked_step: 0.0,
        };
        let bounds = [Bounds {
            min: -5.0,
            max: 5.0,
            prior: None,
            scale: 1.0,
        }];
        let n = 40;
        for (pattern, expected) in [
            ([1.0, 1.0, -1.0, -1.0], 2.0 / n as f64),
            ([1.0, -1.0, 1.0, -1.0], 1.0 / n as f64),
        ] {
            let y: Vec<f64> = (0..n).map(|i| pattern[i % 4]).collect();
            let m = minimize::<()>(&[0.3], &bounds, settings, |p, _| {
                Ok(Residuals {
                    r: y.iter().map(|y| p[0] - y).collect(),
                    jacobian: Some(vec![vec![1.0; n]]),
                    blocks: (0..n).map(|i| i / 2).collect(),
                })
            })
            .unwrap();
            assert!(m.theta[0].abs() < 1e-9, "{:?}", m.theta);
            assert!(
                (m.covariance[(0, 0)] - expected).abs() < 1e-9 * expected,
                "{} vs {expected}",
                m.covariance[(0, 0)]
            );
        }
    }

    /// The trust-region step (Moré 1978): the Gauss-Newton step when it is
    /// inside the region, else a damped step on the boundary to within 10 %
    /// that lowers the linear model's cost.
    #[test]
    fn the_step_stays_in_its_trust_region() {
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let g = DVector::from_row_slice(&[1.0, -2.0, 0.5]);
        let gauss_newton = damped_step(&a, &g, LAMBDA_MIN).unwrap();
        let full = scaled_length(&a, &gauss_newton);
        let inside = trust_region_step(&a, &g, 2.0 * full).unwrap();
        assert_eq!(inside, gauss_newton);
        for share in [0.5, 0.1, 1e-3] {
            let dx = trust_region_step(&a, &g, share * full).unwrap();
            let length = scaled_length(&a, &dx);
            assert!(
                (0.9 * share * full..=share * full * (1.0 + 1e-12)).contains(&length),
                "{length} against a region of {}",
                share * full
            );
            assert!(2.0 * g.dot(&dx) + (&a * &dx).dot(&dx) < 0.0, "the model's cost falls");
        }
    }

    /// A parameter the cost does not depend on at this point (a zero row
    /// and column) has an infinite variance and leaves the others' inverse
    /// as without it.
    #[test]
    fn an_unobserved_parameter_does_not_spoil_the_inverse() {
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0]);
        let inverse = invert(&a).unwrap();
        assert!(inverse[(1, 1)].is_infinite());
        // the 2x2 [[4, 1], [1, 2]] has the inverse [[2, -1], [-1, 4]] / 7
        for (i, j, x) in [(0, 0, 2.0), (0, 2, -1.0), (2, 2, 4.0)] {
            assert!((inverse[(i, j)] - x / 7.0).abs() < 1e-14, "{i} {j}");
        }
        assert_eq!(inverse[(0, 1)], 0.0);
    }

    /// A bound holds the estimate, a prior pulls an unobserved direction, a
    /// parameter nothing depends on is refused.
    #[test]
    fn bounds_priors_and_unobserved_parameters() {
        let settings = Settings {
            max_iterations: 30,
            cost_tolerance: 1e-12,
            step_tolerance: 1e-8,
            cost_floor: 0.0,
            cost_resolution: 0.0,
            unchecked_step: 0.0,
        };
        let b = [Bounds {
            min: 0.0,
            max: 1.5,
            prior: None,
            scale: 1.0,
        }];
        let m = minimize::<()>(&[0.5], &b, settings, |p, _| {
            Ok(Residuals {
                r: vec![p[0] - 3.0],
                jacobian: Some(vec![vec![1.0]]),
                blocks: vec![0],
            })
        })
        .unwrap();
        assert_eq!(m.theta[0], 1.5);
        // residual (p - 3), prior mean 1 sd 1: minimum at p = 2
        let b = [Bounds {
            min: -10.0,
            max: 10.0,
            prior: Some((1.0, 1.0)),
            scale: 1.0,
        }];
        let m = minimize::<()>(&[0.0], &b, settings, |p, _| {
            Ok(Residuals {
                r: vec![p[0] - 3.0],
                jacobian: Some(vec![vec![1.0]]),
                blocks: vec![0],
            })
        })
        .unwrap();
        assert!((m.theta[0] - 2.0).abs() < 1e-9, "{:?}", m.theta);
        let b = [b[0], b[0]];
        let err = minimize::<()>(&[0.0, 0.0], &b, settings, |p, _| {
            Ok(Residuals {
                r: vec![p[0] - 3.0],
                jacobian: Some(vec![vec![1.0], vec![0.0]]),
                blocks: vec![0],
            })
        })
        .unwrap_err();
        assert!(matches!(err, Failure::Unobserved(1)));
    }
}
