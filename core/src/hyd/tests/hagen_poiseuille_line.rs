//! Hagen-Poiseuille: the steady laminar pressure drop of a line is
//! `dp = 128 mu L Q / (pi d^4)` (seed 000 ch. 2.4, PHYSICS.md). Every modal
//! model reproduces it exactly at zero frequency, whatever the number of modes.

use super::line_support::*;
use crate::hyd::line::{LineModel, LineParams};

/// A loss factor scales the friction number and with it the steady drop:
/// `loss_factor` times the Hagen-Poiseuille resistance (within 1e-5), for
/// every model with 3 modes.
#[test]
fn loss_factor_scales_the_steady_drop() {
    let fluid = oil(1.6e-4);
    let (l, d) = (2.0_f64, 4e-3_f64);
    let r_hp = 128.0 * fluid.dynamic_viscosity() * l / (std::f64::consts::PI * d.powi(4));
    for model in [LineModel::Q, LineModel::P, LineModel::PQ] {
        for loss in [0.7, 1.5] {
            let p = LineParams {
                length: l,
                radius: d / 2.0,
                modes: 3,
                window: true,
                reference_pressure: 0.0,
            };
            let (m, line) = line_model_with_loss(p, &fluid, kinds(model)[0], kinds(model)[1], loss);
            let w = 1e-7 / line.constants().t;
            let h = modal_transfer(&m, kinds(model), w);
            let r = match model {
                LineModel::Q => (h[0][0] - h[0][1] - h[1][0] + h[1][1]).re,
                LineModel::P => 1.0 / h[0][0].re,
                LineModel::PQ => h[1][1].re,
            };
            assert!(
                (r / (loss * r_hp) - 1.0).abs() < 1e-5,
                "{model:?} loss {loss}: {r} vs {}",
                loss * r_hp
            );
        }
    }
}

/// The zero-frequency limit of the linearised line (`omega T = 1e-7`) gives
/// the Hagen-Poiseuille resistance within 1e-5 for the Q-, P- and PQ-models
/// with 1, 3 and 10 modes, windowed or not.
#[test]
fn steady_laminar_drop_is_hagen_poiseuille_for_every_model() {
    let fluid = oil(1.6e-4);
    let (l, d) = (2.0_f64, 4e-3_f64);
    let r_hp = 128.0 * fluid.dynamic_viscosity() * l / (std::f64::consts::PI * d.powi(4));
    for model in [LineModel::Q, LineModel::P, LineModel::PQ] {
        for modes in [1, 3, 10] {
            for window in [true, false] {
                let p = LineParams {
                    length: l,
                    radius: d / 2.0,
                    modes,
                    window,
                    reference_pressure: 0.0,
                };
                let (m, line) = line_model(p, &fluid, kinds(model)[0], kinds(model)[1]);
                let w = 1e-7 / line.constants().t;
                let h = modal_transfer(&m, kinds(model), w);
                // through-flow Q from a to b: inflow Q at a, -Q at b
                let r = match model {
                    // P_a - P_b for Q_a = 1, Q_b = -1
                    LineModel::Q => (h[0][0] - h[0][1] - h[1][0] + h[1][1]).re,
                    // flow Q_a for P_a = 1, P_b = 0 is 1/R
                    LineModel::P => 1.0 / h[0][0].re,
                    // P_b for Q_b = -1 and P_a = 0 is -R
                    LineModel::PQ => h[1][1].re,
                };
                assert!(
                    (r / r_hp - 1.0).abs() < 1e-5,
                    "{model:?} n={modes} window={window}: {r} vs {r_hp}"
                );
            }
        }
    }
}
