//! The structure stage: structural nodes (six unknowns each, scales 1e-3 m
//! and 1e-3 rad), a check of every section, the structural elements (and,
//! with [`CylinderModel::EquivalentRods`], the cylinders' equivalent
//! rods), then the supports.

use nalgebra::Vector3;

use super::super::fault::Faults;
use super::context::BuildContext;
use super::options::CylinderModel;
use super::section::section_properties;
use super::spec::build_all;
use super::{StructuralNode, equivalent_rod};
use crate::mech::add_node;
use crate::model::Prescribed;

/// Scale of a node's translations, m.
const TRANSLATION_SCALE: f64 = 1e-3;
/// Scale of a node's rotation vector, rad.
const ROTATION_SCALE: f64 = 1e-3;

/// Nodes, sections, elements and supports, in that order.
pub(super) fn build_structure(ctx: &mut BuildContext) {
    let s = &ctx.d.structure;
    for n in &s.nodes {
        let p = Vector3::from(n.position_m);
        if p.iter().any(|x| !x.is_finite()) {
            ctx.faults
                .push(format!("structure.nodes ({})", n.id), "position_m must be finite");
        }
        let dofs = add_node(&mut ctx.model, &n.id, TRANSLATION_SCALE, ROTATION_SCALE);
        ctx.register_node(StructuralNode {
            id: n.id.clone(),
            position: p,
            dofs,
        });
    }
    for (i, sec) in s.sections.iter().enumerate() {
        let location = format!("structure.sections[{i}] ({})", sec.id);
        let mut f = Faults::new();
        section_properties(sec, &s.materials, &mut f);
        for fault in f.as_slice() {
            ctx.faults.push(location.clone(), fault.message.clone());
        }
    }
    build_all(ctx, &s.elements);
    if ctx.options.cylinders != CylinderModel::Hydraulic {
        equivalent_rod::build_equivalent_rods(ctx, s.elements.len());
    }
    for (i, sup) in s.supports.iter().enumerate() {
        let location = format!("structure.supports[{i}]");
        if let Some(node) = ctx.node(&location, "node", &sup.node) {
            for dof in &sup.fixed {
                let id = node.dofs.ids()[dof.index()];
                if let Err(e) = ctx.model.prescribe(id, Prescribed::Constant(0.0)) {
                    ctx.faults.push(location.clone(), e.to_string());
                }
            }
        }
    }
}
