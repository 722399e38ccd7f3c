//! Reduced flexible bodies (seed 001 ch. 2.2): a substructure of beams on
//! interface nodes, reduced by Craig-Bampton to its interface dofs and
//! `modes` fixed-interface modes (modal unknowns scaled 1e-3), with gravity
//! applied inside the body.

use nalgebra::Vector3;

use super::super::components::ReducedBodySpec;
use super::super::fault::Faults;
use super::StructuralNode;
use super::context::{BuildContext, boxed};
use super::spec::BuildSpec;
use crate::mech::NodeDofs;
use crate::mech::reduced::{CraigBampton, ReducedBody, add_modal_unknowns};

/// Scale of a modal amplitude.
const MODAL_SCALE: f64 = 1e-3;

impl BuildSpec for ReducedBodySpec {
    const LIST: &'static str = "reduced_bodies";

    fn spec_id(&self) -> &str {
        &self.id
    }

    fn build(&self, ctx: &mut BuildContext, location: &str) {
        let r = self;
        let gravity = ctx.d.structure.gravity_m_s2.map_or(Vector3::zeros(), Vector3::from);
        let interface: Vec<Option<StructuralNode>> = r
            .interface
            .iter()
            .enumerate()
            .map(|(k, id)| ctx.node(location, &format!("interface[{k}]"), id))
            .collect();
        let Some(interface) = interface.into_iter().collect::<Option<Vec<_>>>() else {
            return;
        };
        let positions: Vec<Vector3<f64>> = interface.iter().map(|n| n.position).collect();
        let mut faults = Faults::new();
        let sub = r.substructure(location, &positions, |s| ctx.section(location, s), &mut faults);
        for f in faults.as_slice() {
            ctx.faults.push(f.location.clone(), f.message.clone());
        }
        let Some(sub) = sub else { return };
        let reduction = match CraigBampton::new(sub, r.modes) {
            Ok(c) => c,
            Err(e) => {
                ctx.faults.push(location, e.to_string());
                return;
            }
        };
        let modal = add_modal_unknowns(&mut ctx.model, &r.id, r.modes, MODAL_SCALE);
        let dofs: Vec<NodeDofs> = interface.iter().map(|n| n.dofs).collect();
        let body = ReducedBody::new(r.id.clone(), reduction, &dofs, &modal, gravity, r.damping_ratio);
        ctx.add(location, boxed(body));
    }
}
