//! Assembly cost of a Craig-Bampton reduced body (seed 001 ch. 2.2) against
//! the full beam substructure it replaces, measured in the same run: a 2 m
//! steel arm of 40 Reissner beams (246 unknowns) versus its reduction on the
//! two end nodes with 8 fixed-interface modes (20 unknowns, one element).
//! Both are assembled (residual and iteration matrix) at the same rigidly
//! rotated and slightly bent state.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::math::exp;
use hydrotwin_core::mech::reduced::{CraigBampton, ReducedBody, Substructure, SubstructureBeam, add_modal_unknowns};
use hydrotwin_core::mech::{BeamOrientation, NodeDofs, ReissnerBeam, SectionProperties, add_node};
use hydrotwin_core::model::{Assembler, Coefficients, Model};
use nalgebra::Vector3;

const ELEMENTS: usize = 40;
const MODES: usize = 8;

fn section() -> SectionProperties {
    SectionProperties {
        ea: 2.1e8,
        ga2: 6.7e7,
        ga3: 6.7e7,
        gj: 1.6e4,
        ei2: 2.1e4,
        ei3: 2.1e4,
        rho_a: 7.85,
        rho_j2: 7.85e-4,
        rho_j3: 7.85e-4,
    }
}

fn arm() -> Substructure {
    Substructure {
        name: "arm".into(),
        positions: (0..=ELEMENTS)
            .map(|k| Vector3::new(2.0 * k as f64 / ELEMENTS as f64, 0.0, 0.0))
            .collect(),
        beams: (0..ELEMENTS)
            .map(|k| SubstructureBeam {
                name: format!("b{k}"),
                nodes: [k, k + 1],
                orientation: BeamOrientation::Auxiliary(Vector3::y()),
                section: section(),
            })
            .collect(),
        interface: vec![0, ELEMENTS],
    }
}

/// Every node of the state rotated by `q` about the origin, plus a small bend.
fn rotated_state(model: &Model, nodes: &[(NodeDofs, Vector3<f64>)]) -> Vec<f64> {
    let psi = Vector3::new(0.3, -0.8, 0.5);
    let q = exp(&psi);
    let mut u = vec![0.0; model.len()];
    for (k, (node, x)) in nodes.iter().enumerate() {
        let d = q * x - x + Vector3::new(0.0, 1e-4 * k as f64, 0.0);
        for i in 0..3 {
            u[node.translation[i].0] = d[i];
            u[node.rotation[i].0] = psi[i];
        }
    }
    u
}

fn assembly(c: &mut Criterion) {
    let sub = arm();
    // full beam model
    let mut full = Model::new();
    let nodes: Vec<(NodeDofs, Vector3<f64>)> = sub
        .positions
        .iter()
        .enumerate()
        .map(|(k, x)| (add_node(&mut full, &format!("n{k}"), 1e-3, 1e-3), *x))
        .collect();
    for b in &sub.beams {
        let [i, j] = b.nodes;
        let beam = ReissnerBeam::new(
            b.name.clone(),
            [nodes[i].0, nodes[j].0],
            [sub.positions[i], sub.positions[j]],
            b.orientation,
            b.section,
        )
        .unwrap();
        full.add_element(Box::new(beam)).unwrap();
    }
    // reduced body
    let mut reduced = Model::new();
    let inodes: Vec<(NodeDofs, Vector3<f64>)> = sub
        .interface
        .iter()
        .map(|&k| (add_node(&mut reduced, &format!("n{k}"), 1e-3, 1e-3), sub.positions[k]))
        .collect();
    let q = add_modal_unknowns(&mut reduced, "arm", MODES, 1e-3);
    let cb = CraigBampton::new(sub.clone(), MODES).unwrap();
    let dofs: Vec<NodeDofs> = inodes.iter().map(|n| n.0).collect();
    let body = ReducedBody::new("arm", cb, &dofs, &q, Vector3::new(0.0, 0.0, -9.81), 0.02).unwrap();
    reduced.add_element(Box::new(body)).unwrap();
    println!(
        "full beam model: {} unknowns, {} elements; reduced body: {} unknowns, 1 element",
        full.len(),
        full.elements().len(),
        reduced.len()
    );

    let mut group = c.benchmark_group("reduced_body");
    for (name, model, node_list) in [
        ("full_beam_substructure_assembly", &full, &nodes),
        ("reduced_body_assembly", &reduced, &inodes),
    ] {
        let u = rotated_state(model, node_list);
        let v = vec![1e-2; model.len()];
        let a = vec![0.1; model.len()];
        let coefficients = Coefficients::uniform(model.len(), 1.0, 1e3, 1e6);
        let mut assembler = Assembler::new(model, true);
        group.bench_function(name, |b| {
            b.iter(|| assembler.assemble(model, 0.0, black_box(&u), &v, &a, Some(&coefficients)))
        });
    }
    group.finish();
}

criterion_group!(benches, assembly);
criterion_main!(benches);
