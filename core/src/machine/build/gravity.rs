//! Gravity (seed 000 ch. 3.1.1): an external load on every mass point the
//! elements reported, one gravity element per node so that each stays a
//! small dense block (one element over every mass point would couple all
//! nodes in one local matrix that every evaluation clears and scatters).

use nalgebra::Vector3;

use super::context::{BuildContext, boxed};
use crate::mech::{Gravity, GravityPoint};
use crate::model::UnknownId;

/// Where gravity faults are reported.
const LOCATION: &str = "structure.gravity_m_s2";

/// One gravity element per node carrying mass points, in the order the nodes first appear.
pub(super) fn build_gravity(ctx: &mut BuildContext) {
    let Some(g) = ctx.d.structure.gravity_m_s2 else { return };
    let g = Vector3::from(g);
    if g.iter().any(|x| !x.is_finite()) {
        ctx.faults.push(LOCATION, "must be finite");
        return;
    }
    if ctx.gravity_points.is_empty() {
        return;
    }
    let points = std::mem::take(&mut ctx.gravity_points);
    let mut groups: Vec<(UnknownId, Vec<GravityPoint>)> = Vec::new();
    for p in points {
        match groups.iter_mut().find(|(id, _)| *id == p.translation[0]) {
            Some((_, list)) => list.push(p),
            None => groups.push((p.translation[0], vec![p])),
        }
    }
    for (first, list) in groups {
        let node = ctx
            .node_with_translation(first)
            .map_or_else(|| format!("{}", first.0), |n| n.id.clone());
        let gravity = Gravity::new(format!("gravity.{node}"), g, None, &list);
        ctx.add(LOCATION, boxed(gravity));
    }
}
