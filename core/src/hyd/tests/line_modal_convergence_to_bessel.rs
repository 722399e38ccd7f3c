//! The modal line models converge to the exact dissipative line (Bessel
//! J0/J1 friction operator, seed 000 eq. 74) as modes are added; the modal
//! damping constant of eq. 76 is settled against the exact poles.

use super::line_support::*;
use crate::hyd::line::{LineModel, LineParams, MODAL_DAMPING_CONSTANT, modal_frequency_and_damping};
use crate::hyd::line_exact::{exact_transfer, propagation};

fn params_w(modes: usize, window: bool) -> LineParams {
    LineParams {
        length: 2.0,
        radius: 2e-3,
        modes,
        window,
        reference_pressure: 0.0,
    }
}

/// Relative RMS error of each transfer entry over `omega T` in [band / 30, band]
/// (linear grid), the worst of the four entries.
fn band_error(model: LineModel, nu: f64, modes: usize, band: f64, window: bool) -> f64 {
    let fluid = oil(nu);
    let (m, line) = line_model(params_w(modes, window), &fluid, kinds(model)[0], kinds(model)[1]);
    let k = *line.constants();
    let mut num = [[0.0; 2]; 2];
    let mut den = [[0.0; 2]; 2];
    for g in 10..=300 {
        let w = band * g as f64 / 300.0 / k.t;
        let ex = exact_transfer(model, &k, w);
        let mo = modal_transfer(&m, kinds(model), w);
        for e in 0..2 {
            for j in 0..2 {
                num[e][j] += (ex[e][j] - mo[e][j]).norm_sqr();
                den[e][j] += ex[e][j].norm_sqr();
            }
        }
    }
    let mut worst: f64 = 0.0;
    for e in 0..2 {
        for j in 0..2 {
            worst = worst.max((num[e][j] / den[e][j]).sqrt());
        }
    }
    worst
}

/// Mäkinen, Piché & Ellman (2000) / seed 000 ch. 2.4: the modal Q-, P- and
/// PQ-models approach the exact dissipative line as modes are added. Relative
/// RMS error of the four transfer entries over the first two resonances
/// (`omega T` up to 6), Riemann windowing on, line 2 m x 4 mm. At
/// `eps = 0.054` the error falls monotonically from n = 2 to 16 modes and
/// ends below 8-11 %; what remains is the first-order (in `sqrt(eps)`)
/// accuracy of eq. 76's modal friction, which more modes cannot remove. At
/// the Table 1 viscosity (`eps = 0.54`) the floor is 10-25 %.
#[test]
fn modal_line_response_converges_to_the_exact_bessel_line() {
    for (model, floor_low, floor_table1) in [
        (LineModel::Q, 0.08, 0.12),
        (LineModel::P, 0.11, 0.22),
        (LineModel::PQ, 0.10, 0.28),
    ] {
        let errs: Vec<f64> = [2, 4, 8, 16]
            .iter()
            .map(|&n| band_error(model, 1.6e-5, n, 6.0, true))
            .collect();
        for w in errs.windows(2) {
            assert!(w[1] < w[0], "{model:?}: error grew with modes: {errs:?}");
        }
        assert!(errs[3] < floor_low, "{model:?}: {errs:?}");
        let e16 = band_error(model, 1.6e-4, 16, 6.0, true);
        assert!(e16 < floor_table1, "{model:?} at Table 1 viscosity: {e16}");
    }
}

/// Exact pole of the mode with lossless eigenvalue `a`: the root of
/// `Gamma(sigma)^2 + a^2 = 0` near the modal estimate (secant iteration).
fn exact_pole(a: f64, eps: f64) -> C {
    let f = |s: C| {
        let g = propagation(s, eps);
        g * g + a * a
    };
    let (w, e) = modal_frequency_and_damping(a, eps);
    let mut s0 = C::new(-e / 2.0, (w * w - e * e / 4.0).sqrt());
    let mut s1 = s0 * 1.001;
    let (mut f0, mut f1) = (f(s0), f(s1));
    for _ in 0..100 {
        let s2 = s1 - f1 * (s1 - s0) / (f1 - f0);
        s0 = s1;
        f0 = f1;
        s1 = s2;
        f1 = f(s1);
        if (s1 - s0).norm() < 1e-13 * s1.norm() {
            break;
        }
    }
    s1
}

/// Seed 000 eq. 76 / PHYSICS.md: the constant of the modal damping
/// `eps_i = sqrt(a_i eps) / 2 + c eps` is illegible (`eps/8` in the thesis
/// text, `7 eps/16` elsewhere). Against the exact poles (roots of
/// `Gamma(sigma)^2 + a_i^2 = 0` with the Bessel operator) `c = 1/8` is right:
/// its decay rate is within 1 % of the exact one for eps <= 0.5, while
/// `7/16` is 1.7-22 % too high (the "13-21 % high in damping" of the published
/// comparison). The frequency constant of `omega_i` is `1/32` (Hankel's
/// expansion to O(eps)), not the printed `1/16`: its frequency error is
/// smaller for eps <= 0.24 and less than half for eps <= 0.1.
#[test]
fn modal_damping_constant_against_exact_poles() {
    assert_eq!(MODAL_DAMPING_CONSTANT, 1.0 / 8.0);
    for &eps in &[0.01, 0.1, 0.24, 0.5] {
        for i in 1..=4 {
            let a = i as f64 * std::f64::consts::PI;
            let exact = exact_pole(a, eps);
            let r = (a * eps).sqrt();
            let decay = |c: f64| (r / 2.0 + c * eps) / 2.0;
            let err_8 = (decay(1.0 / 8.0) + exact.re).abs() / exact.re.abs();
            let err_716 = (decay(7.0 / 16.0) + exact.re).abs() / exact.re.abs();
            assert!(err_8 < 0.01, "eps {eps} mode {i}: c = 1/8 decay error {err_8}");
            assert!(
                err_716 > 0.01 && err_716 > 5.0 * err_8,
                "eps {eps} mode {i}: {err_716} vs {err_8}"
            );
            let damped = |f: f64| {
                let w = a - r / 4.0 + f * eps;
                let e = r / 2.0 + eps / 8.0;
                (w * w - e * e / 4.0).sqrt()
            };
            let (w, _) = modal_frequency_and_damping(a, eps);
            assert!((w - (a - r / 4.0 + eps / 32.0)).abs() < 1e-14);
            let e32 = (damped(1.0 / 32.0) - exact.im).abs() / exact.im;
            let e16 = (damped(1.0 / 16.0) - exact.im).abs() / exact.im;
            if eps <= 0.24 {
                assert!(e32 < e16, "eps {eps} mode {i}: {e32} vs {e16}");
            }
            if eps <= 0.1 {
                assert!(e32 < 0.5 * e16, "eps {eps} mode {i}: {e32} vs {e16}");
            }
            assert!(e32 < 0.004, "eps {eps} mode {i}: frequency error {e32}");
        }
    }
}
