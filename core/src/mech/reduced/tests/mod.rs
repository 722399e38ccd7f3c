//! Reference cases of the reduced flexible body. Shared fixture: a straight
//! steel beam of a rectangular tube along global x, split into `n` Reissner
//! beams, as a substructure and as the full beam model it replaces.

mod cantilever_static;
mod frequency_convergence;
mod jacobians;
mod large_rotation_pendulum;
mod objectivity;
mod validation;

use nalgebra::Vector3;

use super::*;
use crate::mech::{BeamOrientation, NodeDofs, ReissnerBeam, SectionProperties, add_node};
use crate::model::{Model, Prescribed};

pub(crate) const E: f64 = 210e9;
pub(crate) const G: f64 = 80.77e9;
pub(crate) const RHO: f64 = 7850.0;
pub(crate) const LENGTH: f64 = 2.0;
/// Tube 60 x 100 mm, wall 5 mm (axis 2 = global y, axis 3 = global z).
const B: f64 = 0.06;
const H: f64 = 0.1;
const T: f64 = 0.005;

pub(crate) fn area() -> f64 {
    B * H - (B - 2.0 * T) * (H - 2.0 * T)
}

/// Second moment about axis 2 (global y, bending in the x-z plane), m^4.
pub(crate) fn i2() -> f64 {
    (B * H.powi(3) - (B - 2.0 * T) * (H - 2.0 * T).powi(3)) / 12.0
}

/// Second moment about axis 3 (global z, bending in the x-y plane), m^4.
pub(crate) fn i3() -> f64 {
    (H * B.powi(3) - (H - 2.0 * T) * (B - 2.0 * T).powi(3)) / 12.0
}

/// Section of the tube; shear areas `A/2` per axis (thin-walled webs),
/// Bredt torsion constant.
pub(crate) fn section() -> SectionProperties {
    let a = area();
    let (bm, hm) = (B - T, H - T);
    let j = 4.0 * (bm * hm).powi(2) * T / (2.0 * (bm + hm));
    SectionProperties {
        ea: E * a,
        ga2: G * a / 2.0,
        ga3: G * a / 2.0,
        gj: G * j,
        ei2: E * i2(),
        ei3: E * i3(),
        rho_a: RHO * a,
        rho_j2: RHO * i2(),
        rho_j3: RHO * i3(),
    }
}

/// The beam as a substructure with the given interface nodes (indices 0..=n).
pub(crate) fn straight_beam(n: usize, interface: Vec<usize>) -> Substructure {
    let positions = (0..=n)
        .map(|k| Vector3::new(LENGTH * k as f64 / n as f64, 0.0, 0.0))
        .collect();
    let beams = (0..n)
        .map(|k| SubstructureBeam {
            name: format!("b{k}"),
            nodes: [k, k + 1],
            orientation: BeamOrientation::Auxiliary(Vector3::y()),
            section: section(),
        })
        .collect();
    Substructure {
        name: "arm".into(),
        positions,
        beams,
        interface,
    }
}

/// A model holding only the reduced body; returns it with the interface nodes.
pub(crate) fn reduced_model(sub: Substructure, modes: usize) -> (Model, Vec<NodeDofs>) {
    let cb = CraigBampton::new(sub, modes).unwrap();
    let mut model = Model::new();
    let nodes: Vec<NodeDofs> = (0..cb.interface_nodes())
        .map(|k| add_node(&mut model, &format!("i{k}"), 1e-3, 1e-3))
        .collect();
    let q = add_modal_unknowns(&mut model, "arm", cb.modes(), 1e-3);
    let body = ReducedBody::new("arm", cb, &nodes, &q, Vector3::zeros(), 0.0).unwrap();
    model.add_element(Box::new(body)).unwrap();
    (model, nodes)
}

/// The full beam model of the same substructure; returns it with all nodes.
pub(crate) fn full_model(sub: &Substructure) -> (Model, Vec<NodeDofs>) {
    let mut model = Model::new();
    let nodes: Vec<NodeDofs> = (0..sub.positions.len())
        .map(|k| add_node(&mut model, &format!("n{k}"), 1e-3, 1e-3))
        .collect();
    for b in &sub.beams {
        let [i, j] = b.nodes;
        let beam = ReissnerBeam::new(
            b.name.clone(),
            [nodes[i], nodes[j]],
            [sub.positions[i], sub.positions[j]],
            b.orientation,
            b.section,
        )
        .unwrap();
        model.add_element(Box::new(beam)).unwrap();
    }
    (model, nodes)
}

/// Holds all six unknowns of a node at zero.
pub(crate) fn clamp(model: &mut Model, node: &NodeDofs) {
    for id in node.ids() {
        model.prescribe(id, Prescribed::Constant(0.0)).unwrap();
    }
}
