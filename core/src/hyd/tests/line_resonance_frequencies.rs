//! Line resonances from the frequency response of the linearised modal
//! model (`K + i omega C`): one end blocked and the other at a large volume
//! resonates at `(2n - 1) c / 4L`, both ends blocked at `n c / 2L`
//! (quarter- and half-wave organ pipes; seed 000 ch. 2.4, PHYSICS.md).

use super::line_support::*;
use crate::hyd::line::{LineModel, LineParams};

/// Peak of `|h(omega)|` in `[lo, hi]` by a fine scan and golden-section refinement.
fn peak(h: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 400;
    let (mut best, mut wbest) = (0.0, lo);
    for k in 0..=n {
        let w = lo + (hi - lo) * k as f64 / n as f64;
        let v = h(w);
        if v > best {
            best = v;
            wbest = w;
        }
    }
    let step = (hi - lo) / n as f64;
    let (mut a, mut b) = (wbest - step, wbest + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if h(c) > h(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// Low-friction line (nu = 1e-8 m^2/s, eps = 3.4e-5), 10 modes: the first
/// four resonance peaks lie within 0.2 % of the organ-pipe frequencies (the
/// remaining shift is the physical friction detuning `sqrt(a eps) / 4`).
#[test]
fn line_resonances_are_quarter_and_half_wave_frequencies() {
    let fluid = oil(1e-8);
    let p = LineParams {
        length: 2.0,
        radius: 2e-3,
        modes: 10,
        window: true,
        reference_pressure: 0.0,
    };
    let c0 = fluid.speed_of_sound(0.0);
    let f_of = |w: f64| w / (2.0 * std::f64::consts::PI);
    // closed-open: PQ-model, pressure held at end a, end b blocked: |P_b / P_a|
    let (m, _) = line_model(p, &fluid, kinds(LineModel::PQ)[0], kinds(LineModel::PQ)[1]);
    for n in 1..=4 {
        let f = (2 * n - 1) as f64 * c0 / (4.0 * p.length);
        let w0 = 2.0 * std::f64::consts::PI * f;
        let w = peak(
            |w| modal_transfer(&m, kinds(LineModel::PQ), w)[1][0].norm(),
            0.8 * w0,
            1.2 * w0,
        );
        assert!(
            (f_of(w) / f - 1.0).abs() < 2e-3,
            "closed-open mode {n}: {} Hz vs {f} Hz",
            f_of(w)
        );
    }
    // closed-closed: Q-model, flow injected at end a, end b blocked: |P_a / Q_a|
    let (m, _) = line_model(p, &fluid, kinds(LineModel::Q)[0], kinds(LineModel::Q)[1]);
    for n in 1..=4 {
        let f = n as f64 * c0 / (2.0 * p.length);
        let w0 = 2.0 * std::f64::consts::PI * f;
        let w = peak(
            |w| modal_transfer(&m, kinds(LineModel::Q), w)[0][0].norm(),
            0.9 * w0,
            1.1 * w0,
        );
        assert!(
            (f_of(w) / f - 1.0).abs() < 2e-3,
            "closed-closed mode {n}: {} Hz vs {f} Hz",
            f_of(w)
        );
    }
}

/// With entrained air the line is linearised at its reference pressure: a
/// blocked line with 0.5 % air (oil 1.1 GPa, kappa 1.4) at 50 bar gauge
/// rings at `c / 2L` with `c = sqrt(B(50 bar) / rho)`, B from the mixture
/// law evaluated here by hand (`1/B = (1/B_oil + r/(kappa p)) / (1 + r)`,
/// `r = x/(1-x) (p_atm/p)^(1/kappa)`: 1050.84 MPa, c = 1160.7 m/s), not
/// at the 28 MPa of 0 bar gauge (190 m/s).
#[test]
fn a_line_with_air_rings_at_the_wave_speed_of_its_reference_pressure() {
    use crate::hyd::{BulkModulus, Fluid, P_ATM};
    let (x, kappa, oil, rho) = (0.005, 1.4, 1.1e9, 780.0);
    let fluid = Fluid::new(
        rho,
        BulkModulus::EntrainedAir {
            oil,
            air_fraction: x,
            kappa,
        },
        1e-8,
    )
    .unwrap();
    let p_ref = 50e5;
    let pa = p_ref + P_ATM;
    let r = x / (1.0 - x) * (P_ATM / pa).powf(1.0 / kappa);
    let b = (1.0 + r) / (1.0 / oil + r / (kappa * pa));
    assert!((b / 1.05084e9 - 1.0).abs() < 1e-5, "{b}");
    let c = (b / rho).sqrt();
    let p = LineParams {
        length: 2.0,
        radius: 2e-3,
        modes: 10,
        window: true,
        reference_pressure: p_ref,
    };
    let (m, _) = line_model(p, &fluid, kinds(LineModel::Q)[0], kinds(LineModel::Q)[1]);
    let f = c / (2.0 * p.length);
    let w0 = 2.0 * std::f64::consts::PI * f;
    let w = peak(
        |w| modal_transfer(&m, kinds(LineModel::Q), w)[0][0].norm(),
        0.9 * w0,
        1.1 * w0,
    );
    let f_model = w / (2.0 * std::f64::consts::PI);
    assert!((f_model / f - 1.0).abs() < 2e-3, "{f_model} Hz vs {f} Hz");
}
