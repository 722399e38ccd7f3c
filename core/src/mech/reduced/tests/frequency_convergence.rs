//! Natural frequencies of the reduced body against the full beam model it
//! replaces and against Euler-Bernoulli closed forms (Blevins, Formulas for
//! Natural Frequency and Mode Shape, table 8-1: `f = lambda^2 / (2 pi L^2) sqrt(E I / (rho A))`,
//! clamped-free `lambda_1 = 1.87510`, free-free `lambda_1 = 4.73004`).
//!
//! ```text
//!  cantilever:  |=o====o====o====o====o     interface: root (frame) and tip
//!  free-free:    o====o====o====o====o      interface: both ends
//! ```

use super::*;
use crate::solve::modes::linearized_modes;

fn euler_bernoulli_hz(lambda: f64, i: f64) -> f64 {
    lambda * lambda / (2.0 * std::f64::consts::PI * LENGTH * LENGTH) * (E * i / (RHO * area())).sqrt()
}

/// Frequencies (Hz) of the flexible modes of a model at rest, rigid-body
/// (zero) modes left out.
fn flexible_hz(model: &Model) -> Vec<f64> {
    let z = vec![0.0; model.len()];
    linearized_modes(model, 0.0, &z, &z, &z)
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .filter(|f| *f > 1.0)
        .collect()
}

/// Fixed-interface modes of a substructure clamped at its root only are the
/// cantilever's modes: the first bending frequencies in both planes are the
/// Euler-Bernoulli ones within the discretisation and shear error of 20
/// linear elements (0.5 %, measured 0.2-0.3 %).
#[test]
fn fixed_interface_modes_of_a_root_clamped_beam_match_euler_bernoulli_cantilever() {
    let cb = CraigBampton::new(straight_beam(20, vec![0]), 4).unwrap();
    let w = cb.fixed_interface_frequencies();
    let f: Vec<f64> = w.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect();
    let weak = euler_bernoulli_hz(1.87510, i3());
    let strong = euler_bernoulli_hz(1.87510, i2());
    assert!((f[0] / weak - 1.0).abs() < 5e-3, "{} vs {weak}", f[0]);
    assert!((f[1] / strong - 1.0).abs() < 5e-3, "{} vs {strong}", f[1]);
}

/// Craig-Bampton is a Rayleigh-Ritz reduction: the reduced cantilever's
/// frequencies lie above the full model's and approach them as modes are
/// added (0, 2, 4, 8, 16, 32 fixed-interface modes: measured errors of the
/// lowest three 0.58, 4.7e-3, 1.3e-3, 1.7e-4, 3.7e-5, ...); with all 90
/// interior modes the basis is complete and the full model is reproduced.
/// Both sides go through the dense non-symmetric eigensolver of the model's
/// state matrix, whose eigenvalues carry a relative error of a few 1e-7
/// here (axial modes 3 orders above bending), hence the 1e-6 margins.
/// Root clamped in the model, tip as second interface node.
#[test]
fn reduced_cantilever_frequencies_converge_to_the_full_model_from_above() {
    let n = 16;
    let sub = straight_beam(n, vec![0, n]);
    let (mut full, nodes) = full_model(&sub);
    clamp(&mut full, &nodes[0]);
    let exact = flexible_hz(&full);
    let mut previous = f64::INFINITY;
    for modes in [0, 2, 4, 8, 16, 32, 6 * (n - 1)] {
        let (mut red, inodes) = reduced_model(sub.clone(), modes);
        clamp(&mut red, &inodes[0]);
        let f = flexible_hz(&red);
        let mut worst: f64 = 0.0;
        for k in 0..3 {
            assert!(
                f[k] >= exact[k] * (1.0 - 1e-6),
                "{modes} modes: mode {k} {} below {}",
                f[k],
                exact[k]
            );
            worst = worst.max(f[k] / exact[k] - 1.0);
        }
        if modes == 16 {
            assert!(worst < 1e-4, "16 modes: error {worst}");
        }
        assert!(
            worst <= previous + 1e-6,
            "{modes} modes: error {worst} grew from {previous}"
        );
        previous = worst;
    }
    assert!(previous.abs() < 1e-6, "complete basis: error {previous}");
}

/// A free-free beam reduced on its two end nodes: the six rigid-body modes
/// are kept exactly (all at zero), the first flexible frequencies converge
/// to the full model's (2, 6, 12, 24, 48 modes: measured 5.3e-3, 5.3e-3,
/// 7.3e-4, 4.6e-5, 2.6e-6), and the full model matches Euler-Bernoulli free-free
/// (`lambda_1 = 4.73004`) within the discretisation error (1 %).
#[test]
fn reduced_free_free_beam_converges_to_full_model_and_euler_bernoulli() {
    let n = 16;
    let sub = straight_beam(n, vec![0, n]);
    let (full, _) = full_model(&sub);
    let exact = flexible_hz(&full);
    let weak = euler_bernoulli_hz(4.73004, i3());
    assert!((exact[0] / weak - 1.0).abs() < 1e-2, "{} vs {weak}", exact[0]);
    let errors: Vec<f64> = [2, 6, 12, 24, 48]
        .iter()
        .map(|&modes| {
            let (red, _) = reduced_model(sub.clone(), modes);
            let f = flexible_hz(&red);
            (0..2).map(|k| f[k] / exact[k] - 1.0).fold(0.0, f64::max)
        })
        .collect();
    assert!(errors.windows(2).all(|w| w[1] <= w[0] + 1e-9), "{errors:?}");
    assert!(errors[4] < 1e-5 && errors[4] < errors[0] * 1e-2, "{errors:?}");
}
