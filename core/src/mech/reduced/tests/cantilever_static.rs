//! A cantilever with a tip load, reduced with its tip as an interface node:
//! the static constraint modes reproduce the full model's static response
//! to interface loads exactly (seed 001 eq. 2.10, `G_sm = -K_ss^-1 K_sm`),
//! so the tip deflection equals the full beam model's, and both equal the
//! Timoshenko closed form `P L^3 / (3 E I) + P L / (G A_s)`; the recovered
//! bending moment at the midpoint of beam k is `P (L - x_k)`.
//!
//! ```text
//!   fixed |==b0==b1== ... ==b15==o-> P (+y)
//! ```

use nalgebra::Vector3;

use super::*;
use crate::mech::{MomentKind, NodalLoad};
use crate::solve::{State, StaticOptions, solve_static};

const P: f64 = 10.0;

fn tip_static(model: &mut Model, tip: NodeDofs) -> Vec<f64> {
    let load = NodalLoad::new(
        "tip",
        tip,
        Vector3::new(0.0, P, 0.0),
        Vector3::zeros(),
        MomentKind::Spatial,
        None,
    )
    .unwrap();
    model.add_element(Box::new(load)).unwrap();
    let sol = solve_static(
        model,
        &State::zeros(model.len(), 0.0),
        &[],
        &StaticOptions::default(),
        |_| {},
    )
    .unwrap();
    sol.state.u
}

#[test]
fn cantilever_tip_load_matches_full_beam_model_and_timoshenko() {
    let n = 16;
    let sub = straight_beam(n, vec![0, n]);
    let (mut full, nodes) = full_model(&sub);
    clamp(&mut full, &nodes[0]);
    let u_full = tip_static(&mut full, nodes[n]);
    let (mut red, inodes) = reduced_model(sub, 2);
    clamp(&mut red, &inodes[0]);
    let u_red = tip_static(&mut red, inodes[1]);
    let tip_full = u_full[nodes[n].translation[1].0];
    let tip_red = u_red[inodes[1].translation[1].0];
    let rot_full = u_full[nodes[n].rotation[2].0];
    let rot_red = u_red[inodes[1].rotation[2].0];
    // both are the same linear model; the full one is geometrically exact, whose
    // nonlinearity at tip deflection / L ~ 7e-5 is of relative order 5e-9
    assert!((tip_red / tip_full - 1.0).abs() < 1e-6, "{tip_red} vs {tip_full}");
    assert!((rot_red / rot_full - 1.0).abs() < 1e-6, "{rot_red} vs {rot_full}");
    let closed = P * LENGTH.powi(3) / (3.0 * E * i3()) + P * LENGTH / (G * area() / 2.0);
    assert!((tip_full / closed - 1.0).abs() < 2e-3, "{tip_full} vs {closed}");

    // stress recovery from the reduced coordinates
    let body = red.element_index("arm").unwrap();
    let z = vec![0.0; red.len()];
    let out = red.element_outputs(body, 0.0, &u_red, &z, &z);
    for k in 0..n {
        let x_mid = LENGTH * (k as f64 + 0.5) / n as f64;
        let m3 = out[6 * k + 5];
        let q2 = out[6 * k + 1];
        assert!(
            (m3.abs() / (P * (LENGTH - x_mid)) - 1.0).abs() < 1e-5,
            "beam {k}: M3 {m3}"
        );
        assert!((q2.abs() / P - 1.0).abs() < 1e-5, "beam {k}: Q2 {q2}");
    }
}
