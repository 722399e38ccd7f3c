//! A cylinder as an equivalent rod (seed 000 ch. 3.1.1): the structure's
//! statics without the circuit see each cylinder as a rod of its hydraulic
//! stiffness at the reference stroke,
//!
//! ```text
//! k_h = B (A_A^2 / V_A + A_B^2 / V_B),   EA = k_h L,
//! V_A = V_A0 + A_A x_ref,   V_B = V_B0 + A_B (stroke - x_ref),
//! ```
//!
//! with `B` the oil's bulk modulus (no entrained air) and `L` the reference
//! pin-to-pin length. The rod is massless and takes the cylinder's id.

use super::super::cylinder::CylinderSpec;
use super::MachineCylinder;
use super::context::BuildContext;
use super::cylinder::ResolvedCylinder;
use super::fluid::oil_bulk_modulus;
use super::options::{CylinderModel, STROKE_ROD_STIFFENING};
use super::structural_elements::rod;
use crate::coupled::CylinderGeometry;
use crate::mech::LengthControlledRod;
use crate::model::{Element, Signal};

/// Piston and annulus areas of the equivalent rod and of the chamber
/// pressures that balance its force: `A_A = (pi/4) D^2`,
/// `A_B = A_A - (pi/4) d^2`. (These round differently from
/// [`CylinderGeometry::area_a`] and [`CylinderGeometry::area_b`] in the last
/// bit; the initial states computed so far rest on this form.)
pub fn equivalent_rod_areas(g: &CylinderGeometry) -> (f64, f64) {
    let area_a = std::f64::consts::PI / 4.0 * g.piston_diameter.powi(2);
    let area_b = area_a - std::f64::consts::PI / 4.0 * g.rod_diameter.powi(2);
    (area_a, area_b)
}

/// Hydraulic stiffness `k_h` of the module docs, N/m.
fn hydraulic_stiffness(bulk: f64, g: &CylinderGeometry, reference_stroke: f64) -> f64 {
    let (area_a, area_b) = equivalent_rod_areas(g);
    let volume_a = g.dead_volume_a + area_a * reference_stroke;
    let volume_b = g.dead_volume_b + area_b * (g.stroke - reference_stroke);
    bulk * (area_a * area_a / volume_a + area_b * area_b / volume_b)
}

/// The equivalent rods of every cylinder, placed after the `elements`
/// structural elements (their locations continue that list).
pub(super) fn build_equivalent_rods(ctx: &mut BuildContext, elements: usize) {
    let d = ctx.d;
    let bulk = d.fluid.as_ref().map_or(0.0, oil_bulk_modulus);
    for (i, c) in d.cylinders.iter().enumerate() {
        let location = format!("structure.elements[{}] ({})", elements + i, c.id);
        build_equivalent_rod(ctx, &location, c, bulk);
    }
}

fn build_equivalent_rod(ctx: &mut BuildContext, location: &str, c: &CylinderSpec, bulk: f64) {
    let cap = ctx.node(location, "cap_node", &c.cap_node);
    let rod_end = ctx.node(location, "rod_node", &c.rod_node);
    let (Some(cap), Some(rod_end)) = (cap, rod_end) else {
        return;
    };
    let ResolvedCylinder {
        cap,
        rod: rod_end,
        geometry,
        reference_stroke,
    } = c.resolve(cap, rod_end);
    let k_h = hydraulic_stiffness(bulk, &geometry, reference_stroke);
    if !(k_h.is_finite() && k_h > 0.0) {
        ctx.faults.push(
            location,
            format!(
                "cylinder {}: no positive hydraulic stiffness for the equivalent rod",
                c.id
            ),
        );
        return;
    }
    let length = (rod_end.position - cap.position).norm();
    let nodes = [c.cap_node.clone(), c.rod_node.clone()];
    let (element, stroke_signal) = if ctx.options.cylinders == CylinderModel::StrokeDrivenRods {
        let signal = ctx.model.signals.add(format!("{}.stroke", c.id), Signal::constant(0.0));
        let rod = LengthControlledRod::new(
            &c.id,
            [cap.dofs.translation, rod_end.dofs.translation],
            [cap.position, rod_end.position],
            STROKE_ROD_STIFFENING * k_h * length,
            0.0,
            Some(signal),
        )
        .map(|r| Box::new(r) as Box<dyn Element>);
        (ctx.add(location, rod), Some(signal))
    } else {
        (rod(ctx, location, &c.id, &nodes, k_h * length, 0.0, None), None)
    };
    if let Some(element) = element {
        ctx.cylinders.push(MachineCylinder {
            id: c.id.clone(),
            element,
            geometry,
            reference_stroke,
            unknowns: None,
            stroke_signal,
        });
    }
}

impl MachineCylinder {
    /// The areas `(A_A, A_B)` of [`equivalent_rod_areas`].
    pub fn equivalent_rod_areas(&self) -> (f64, f64) {
        equivalent_rod_areas(&self.geometry)
    }
}
