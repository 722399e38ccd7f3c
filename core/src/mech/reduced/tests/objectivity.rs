//! Objectivity of the floating frame: a large rigid rotation of the reduced
//! body carries no strain (every node at `c + Q X`, every triad rotated by
//! `Q`), and a deformed body rotated rigidly keeps its strain energy and its
//! recovered stress resultants.

use nalgebra::{DVector, Vector3};

use super::*;
use crate::math::so3::{exp, log};
use crate::model::{Element, EvalContext, LocalContribution, LocalState, Signals};

fn body(modes: usize) -> ReducedBody {
    let n = 8;
    let cb = CraigBampton::new(straight_beam(n, vec![0, 4, n]), modes).unwrap();
    let nodes: Vec<NodeDofs> = (0..3).map(crate::mech::reduced::substructure::local_node).collect();
    let q: Vec<_> = (0..modes).map(|k| crate::model::UnknownId(18 + k)).collect();
    ReducedBody::new("arm", cb, &nodes, &q, Vector3::zeros(), 0.0).unwrap()
}

/// Positions of the interface nodes in the reference configuration.
fn reference(b: &ReducedBody) -> Vec<Vector3<f64>> {
    let s = b.reduction().substructure();
    s.interface.iter().map(|&i| s.positions[i]).collect()
}

/// The local state of `state` moved rigidly: `x -> c + Q x`, `R -> Q R`.
fn rotated(b: &ReducedBody, state: &[f64], q: &nalgebra::Matrix3<f64>, c: &Vector3<f64>) -> Vec<f64> {
    let mut out = state.to_vec();
    for (k, x) in reference(b).iter().enumerate() {
        let at = 6 * k;
        let u = Vector3::new(state[at], state[at + 1], state[at + 2]);
        let psi = Vector3::new(state[at + 3], state[at + 4], state[at + 5]);
        let moved = c + q * (x + u) - x;
        let psi_new = log(&(q * exp(&psi)));
        out[at..at + 3].copy_from_slice(moved.as_slice());
        out[at + 3..at + 6].copy_from_slice(psi_new.as_slice());
    }
    out
}

fn residual(b: &ReducedBody, u: &[f64]) -> DVector<f64> {
    let z = vec![0.0; u.len()];
    let signals = Signals::new();
    let mut out = LocalContribution::new(u.len());
    b.evaluate(
        &EvalContext {
            t: 0.0,
            signals: &signals,
        },
        &LocalState { u, v: &z, a: &z },
        &mut out,
    );
    out.residual
}

/// Rigid rotations of 2.5 rad and 3.1 rad (about skew axes) and a
/// translation: elastic coordinates, forces and resultants vanish to rounding.
#[test]
fn large_rigid_rotation_gives_no_spurious_strain() {
    let b = body(4);
    let zero = vec![0.0; 18 + 4];
    for (axis, angle) in [(Vector3::new(1.0, 2.0, -0.5), 2.5), (Vector3::new(-0.3, 0.2, 1.0), 3.1)] {
        let q = exp(&(axis.normalize() * angle));
        let u = rotated(&b, &zero, &q, &Vector3::new(0.4, -1.0, 2.0));
        let e = b.elastic_coordinates(&u);
        assert!(e.amax() < 1e-14, "elastic coordinates {e}");
        let r = residual(&b, &u);
        // force scale: EA times a strain of 1e-12
        assert!(r.amax() < E * area() * 1e-12, "residual {r}");
        for res in b.beam_resultants(&u) {
            assert!(res.iter().all(|x| x.abs() < 1e-3), "{res:?}");
        }
    }
}

/// A deformed state (tip bent by about 1 mm, modal coordinates non-zero)
/// rotated rigidly by 2 rad: strain energy and resultants are unchanged.
/// The relative rotation measure `T(Psi_bar)(Psi_j - Psi0)` is exact to first
/// order in the relative rotation (~1e-3 rad here), so the energy may differ
/// in relative terms of order 1e-3 at most; measured far below, and the
/// relative-displacement part is exact.
#[test]
fn rotated_deformed_body_keeps_its_strain_energy_and_resultants() {
    let b = body(4);
    let mut u = vec![0.0; 22];
    // middle node and tip bent in y with rotations about z
    u[6 + 1] = 0.3e-3;
    u[6 + 5] = 0.5e-3;
    u[12 + 1] = 1.0e-3;
    u[12 + 5] = 0.7e-3;
    u[12] = 2e-5;
    u[18] = 1e-4;
    u[20] = -5e-5;
    let energy = b.strain_energy(&u);
    let res = b.beam_resultants(&u);
    let q = exp(&(Vector3::new(0.3, -1.0, 0.6).normalize() * 2.0));
    let w = rotated(&b, &u, &q, &Vector3::new(1.0, 0.5, -0.2));
    let energy_rot = b.strain_energy(&w);
    assert!((energy_rot / energy - 1.0).abs() < 1e-3, "{energy_rot} vs {energy}");
    let scale = res.iter().flat_map(|r| r.iter()).fold(0.0_f64, |m, x| m.max(x.abs()));
    for (r0, r1) in res.iter().zip(b.beam_resultants(&w)) {
        for k in 0..6 {
            assert!((r0[k] - r1[k]).abs() < 1e-3 * scale, "{r0:?} vs {r1:?}");
        }
    }
}
