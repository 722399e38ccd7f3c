//! Natural frequencies of a slender beam from `linearized_spectrum_with`
//! against the Euler-Bernoulli closed forms, as the mesh is refined to 320
//! elements; damping ratios of the undamped structure and the degenerate
//! pairs of its circular section.
//!
//! ```text
//!   clamped                                            free
//!   |>|====o====o====o====  ...  ====o====o====o====o
//!   |>|  x ->           40, 80, 160, 320 elements, L = 1 m
//!   EA = GA2 = GA3 = 1e9 N, radius of gyration r = 1e-3 L (EI = EA r^2 = 1e3 N m^2
//!   about both axes), rho A = 1 kg/m, rho I = rho A r^2
//! ```
//!
//! Through the state matrix, the modes of this beam carried the round-off of
//! `M^-1 K` (rotary inertia modes near 4e15 1/s^2 against 1.2e4 for the first
//! bending mode): the two first bending frequencies of the circular section
//! differed by 3.6e-7 (40 elements), 1.2e-6 (80) and 3.1e-6 (160) relative,
//! 160 elements took 49 s and 320 did not finish in minutes. The
//! conservative structure now goes through `K phi = omega^2 M phi`.

mod common;

use common::{clamp, straight_beam};
use hydrotwin_core::mech::{BeamOrientation, SectionProperties};
use hydrotwin_core::model::Model;
use hydrotwin_core::solve::modes::{Method, ModeKind, ModesOptions, Spectrum, linearized_spectrum_with};
use nalgebra::Vector3;

const R: f64 = 1e-3;

fn section() -> SectionProperties {
    let ea = 1e9;
    SectionProperties {
        ea,
        ga2: ea,
        ga3: ea,
        gj: 2.0 * ea * R * R,
        ei2: ea * R * R,
        ei3: ea * R * R,
        rho_a: 1.0,
        rho_j2: R * R,
        rho_j3: R * R,
    }
}

fn beam(elements: usize, clamped: bool) -> Model {
    let (mut model, nodes, _) = straight_beam(
        Vector3::zeros(),
        Vector3::x(),
        elements,
        BeamOrientation::Auxiliary(Vector3::y()),
        section(),
    );
    if clamped {
        clamp(&mut model, &nodes[0]);
    }
    model
}

fn spectrum(model: &Model, count: Option<usize>, method: Method) -> Spectrum {
    let z = vec![0.0; model.len()];
    linearized_spectrum_with(
        model,
        0.0,
        &z,
        &z,
        &z,
        &ModesOptions {
            count,
            method,
            shapes: false,
        },
    )
    .unwrap()
}

/// Euler-Bernoulli cantilever, `beta_n L` = 1.875104, 4.694091, 7.854757
/// (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1):
/// f2/f1 = 6.266893, f3/f1 = 17.547482.
///
/// The six lowest modes are the first three bending pairs (axial and
/// torsion start near 7.9 kHz). The ratios converge at second order in the
/// element length (one-point integrated linear elements): successive
/// differences of f3/f1 shrink by 4.01 and 4.02 (measured 17.62234,
/// 17.56520, 17.55095, 17.54740 at 40, 80, 160, 320 elements). Their
/// Richardson limit, 17.54622, lies 7.2e-5 relative below Euler-Bernoulli:
/// shear and rotary inertia, which lower mode n by about
/// (beta_n r)^2 (1 + EA/GA) / 2 (Timoshenko's first-order correction, 6.2e-5
/// for the third mode and 3.5e-6 for the first; 5.8e-5 on the ratio), not
/// the 1e-5 one might guess from r/L = 1e-3. Asserted: second-order
/// convergence (difference ratios in [3.8, 4.2]); the errors against the
/// limit decrease; the limit within 1e-4 of Euler-Bernoulli for both ratios;
/// f3/f1 at 320 elements within 1e-3 of 17.547482 (measured 7.7e-5); the
/// undamped structure's damping ratios exactly 0 (below 1e-9 allowed); each
/// bending pair equal to 1e-9 relative (measured up to 2.4e-12).
#[test]
fn slender_cantilever_frequency_ratios_converge_to_euler_bernoulli_up_to_320_elements() {
    let bl = [1.875104068711961_f64, 4.694091132974175, 7.854757438237613];
    let exact = [(bl[1] / bl[0]).powi(2), (bl[2] / bl[0]).powi(2)];
    let mut ratios = Vec::new();
    for elements in [40, 80, 160, 320] {
        let s = spectrum(&beam(elements, true), Some(6), Method::Auto);
        assert_eq!(s.method, Method::Symmetric);
        let f: Vec<f64> = s.modes.iter().map(|m| m.frequency_hz).collect();
        for m in &s.modes {
            assert_eq!(m.kind, ModeKind::Oscillatory, "{m:?}");
            assert!(m.damping_ratio.abs() < 1e-9, "{m:?}");
            assert_eq!(m.damped_frequency_hz, m.frequency_hz);
        }
        for pair in 0..3 {
            let gap = (f[2 * pair + 1] - f[2 * pair]).abs() / f[2 * pair];
            eprintln!("{elements} elements, bending pair {}: gap {gap:.2e}", pair + 1);
            assert!(gap < 1e-9, "{elements} elements, pair {}: {f:?}", pair + 1);
        }
        let r = [f[2] / f[0], f[4] / f[0]];
        eprintln!("{elements} elements: f2/f1 = {:.6}, f3/f1 = {:.6}", r[0], r[1]);
        ratios.push(r);
    }
    for k in 0..2 {
        let d: Vec<f64> = ratios.windows(2).map(|w| w[0][k] - w[1][k]).collect();
        for w in d.windows(2) {
            let order = w[0] / w[1];
            assert!((3.8..=4.2).contains(&order), "ratio {k}: differences {d:?}");
        }
        let limit = ratios[3][k] - d[2] / 3.0;
        let errors: Vec<f64> = ratios.iter().map(|r| (r[k] / limit - 1.0).abs()).collect();
        assert!(errors.windows(2).all(|e| e[1] < e[0]), "ratio {k}: {errors:?}");
        let shear = (limit / exact[k] - 1.0).abs();
        eprintln!(
            "ratio {k}: limit {limit:.6}, Euler-Bernoulli {:.6}, shift {shear:.2e}",
            exact[k]
        );
        assert!(shear < 1e-4, "ratio {k}: limit {limit} vs {}", exact[k]);
    }
    assert!((ratios[3][1] - exact[1]).abs() < 1e-3, "{:?}", ratios[3]);
}

/// The lowest modes by shift-invert subspace iteration (80 elements, 474
/// unknowns, above the dense limit) are those of the dense shifted Cholesky
/// form of the whole problem to 1e-8 relative (measured 1.7e-9: the
/// round-off of the penalty-like shear stiffness, GA L^2 / EI = 1e6).
#[test]
fn subspace_iteration_matches_the_dense_symmetric_solution() {
    let model = beam(80, true);
    let some = spectrum(&model, Some(8), Method::Auto);
    let all = spectrum(&model, None, Method::Auto);
    assert_eq!(some.modes.len(), 8);
    for (a, b) in some.modes.iter().zip(&all.modes) {
        assert!((a.frequency_hz / b.frequency_hz - 1.0).abs() < 1e-8, "{a:?} vs {b:?}");
    }
}

/// A free-free beam (K singular: the shifted factorisation is needed):
/// six neutral rigid-body modes, then the bending pairs with
/// `beta_n L` = 4.730041, 7.853205, 10.995608 (Blevins table 8-1): f2/f1 =
/// 2.756539, f3/f1 = 5.403918 within the discretisation and shear error of
/// 160 elements (measured 1.2e-4 and 3.1e-4; allowed 1e-3).
#[test]
fn free_free_beam_has_six_neutral_modes_and_euler_bernoulli_bending_pairs() {
    let s = spectrum(&beam(160, false), Some(12), Method::Auto);
    let neutral = s.modes.iter().filter(|m| m.kind == ModeKind::Neutral).count();
    assert_eq!(neutral, 6, "{:#?}", s.modes);
    let f: Vec<f64> = s.modes[6..].iter().map(|m| m.frequency_hz).collect();
    let bl = [4.730040744862704_f64, 7.853204624095838, 10.995607838001671];
    for pair in 0..3 {
        assert!((f[2 * pair + 1] / f[2 * pair] - 1.0).abs() < 1e-9, "{f:?}");
    }
    for n in 1..3 {
        let exact = (bl[n] / bl[0]).powi(2);
        let got = f[2 * n] / f[0];
        eprintln!("free-free f{}/f1 = {got:.6}, Euler-Bernoulli {exact:.6}", n + 1);
        assert!((got / exact - 1.0).abs() < 1e-3, "f{}/f1 = {got} vs {exact}", n + 1);
    }
}

/// The balanced state matrix on the same (undamped) beam, 40 elements,
/// agrees with the symmetric solution to 1e-6 and reports damped
/// frequencies equal to the undamped ones.
#[test]
fn state_matrix_method_agrees_with_the_symmetric_one_on_a_coarse_beam() {
    let model = beam(40, true);
    let sym = spectrum(&model, Some(6), Method::Symmetric);
    let state = spectrum(&model, Some(6), Method::StateMatrix);
    assert_eq!(state.method, Method::StateMatrix);
    for (a, b) in sym.modes.iter().zip(&state.modes) {
        assert!((a.frequency_hz / b.frequency_hz - 1.0).abs() < 1e-6, "{a:?} vs {b:?}");
        assert!((b.damped_frequency_hz / b.frequency_hz - 1.0).abs() < 1e-6, "{b:?}");
    }
}
