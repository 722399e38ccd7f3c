//! Hydraulic cylinders of a description (seed 000 ch. 2.6): the spec
//! resolved against the structure (end nodes, SI geometry, reference
//! stroke), then the coupled [`Cylinder`] element on its two chamber nodes
//! with its seal friction (LuGre or tanh, pressure coefficient per bar
//! converted to per Pa) and end-stop cushion.

use super::super::cylinder::{CylinderSpec, FrictionSpec};
use super::context::{BuildContext, boxed};
use super::spec::{BuildSpec, build_all};
use super::{MachineCylinder, StructuralNode};
use crate::coupled::{Cylinder, CylinderConnection, CylinderGeometry, EndStop, Friction, LuGreFriction, TanhFriction};
use crate::units::Unit;

/// A cylinder spec resolved against the structure.
pub(super) struct ResolvedCylinder {
    /// Cap-end node.
    pub cap: StructuralNode,
    /// Rod-end node.
    pub rod: StructuralNode,
    /// Geometry, SI.
    pub geometry: CylinderGeometry,
    /// Stroke in the reference geometry, m.
    pub reference_stroke: f64,
}

/// Stroke in the reference geometry (node positions), m; default half the stroke.
fn reference_stroke(c: &CylinderSpec) -> f64 {
    c.reference_stroke_mm.map_or(0.5 * c.stroke_mm, |s| s) * 1e-3
}

/// Pin-to-pin length of a cylinder at zero stroke: the reference length
/// minus the reference stroke.
pub(super) fn length_at_zero_stroke(c: &CylinderSpec, cap: &StructuralNode, rod: &StructuralNode) -> f64 {
    (rod.position - cap.position).norm() - reference_stroke(c)
}

impl CylinderSpec {
    /// The SI geometry and reference stroke between the resolved end nodes.
    pub(super) fn resolve(&self, cap: StructuralNode, rod: StructuralNode) -> ResolvedCylinder {
        let geometry = CylinderGeometry {
            piston_diameter: self.piston_diameter_mm * 1e-3,
            rod_diameter: self.rod_diameter_mm * 1e-3,
            stroke: self.stroke_mm * 1e-3,
            dead_volume_a: Unit::Litre.to_si(self.dead_volume_a_l),
            dead_volume_b: Unit::Litre.to_si(self.dead_volume_b_l),
            length_at_zero_stroke: length_at_zero_stroke(self, &cap, &rod),
        };
        ResolvedCylinder {
            cap,
            rod,
            geometry,
            reference_stroke: reference_stroke(self),
        }
    }
}

impl FrictionSpec {
    /// The friction model in SI.
    pub(crate) fn to_friction(&self) -> Friction {
        let per_bar = |k: f64| k / 1e5;
        match *self {
            FrictionSpec::None => Friction::None,
            FrictionSpec::LuGre {
                static_n,
                coulomb_n,
                viscous_n_s_m,
                stribeck_m_s,
                bristle_stiffness_n_m,
                bristle_damping_n_s_m,
                pressure_coefficient_per_bar,
            } => Friction::LuGre(LuGreFriction {
                static_force: static_n,
                coulomb_force: coulomb_n,
                viscous_coefficient: viscous_n_s_m,
                stribeck_velocity: stribeck_m_s,
                bristle_stiffness: bristle_stiffness_n_m,
                bristle_damping: bristle_damping_n_s_m,
                pressure_coefficient: per_bar(pressure_coefficient_per_bar),
            }),
            FrictionSpec::Tanh {
                static_n,
                coulomb_n,
                viscous_n_s_m,
                stribeck_m_s,
                tanh_m_s,
                pressure_coefficient_per_bar,
            } => Friction::Tanh(TanhFriction {
                static_force: static_n,
                coulomb_force: coulomb_n,
                viscous_coefficient: viscous_n_s_m,
                stribeck_velocity: stribeck_m_s,
                tanh_velocity: tanh_m_s,
                pressure_coefficient: per_bar(pressure_coefficient_per_bar),
            }),
        }
    }
}

/// The cylinders stage (needs the fluid).
pub(super) fn build_cylinders(ctx: &mut BuildContext) {
    let d = ctx.d;
    if d.cylinders.is_empty() || !ctx.resolve_fluid() {
        return;
    }
    build_all(ctx, &d.cylinders);
}

impl BuildSpec for CylinderSpec {
    const LIST: &'static str = "cylinders";

    fn spec_id(&self) -> &str {
        &self.id
    }

    fn build(&self, ctx: &mut BuildContext, location: &str) {
        let Some(fluid) = ctx.fluid else { return };
        let cap = ctx.node(location, "cap_node", &self.cap_node);
        let rod = ctx.node(location, "rod_node", &self.rod_node);
        let a = ctx.pressure(location, "chamber_a", &self.chamber_a);
        let b = ctx.pressure(location, "chamber_b", &self.chamber_b);
        if self.chamber_a == self.chamber_b {
            ctx.faults
                .push(location, "chamber_a and chamber_b must be different nodes");
            return;
        }
        let (Some(cap), Some(rod), Some((pa, _)), Some((pb, _))) = (cap, rod, a, b) else {
            return;
        };
        let friction = self.friction.to_friction();
        let r = self.resolve(cap, rod);
        let bristle = Cylinder::add_bristle_unknown(&mut ctx.model.unknowns, &self.id, &friction);
        let connection = CylinderConnection {
            cap_position: r.cap.position.into(),
            rod_position: r.rod.position.into(),
            cap: r.cap.dofs.translation,
            rod: r.rod.dofs.translation,
            pressure_a: pa,
            pressure_b: pb,
            bristle,
        };
        let end_stop = self.end_stop.as_ref().map(|e| EndStop {
            stiffness: e.stiffness_n_m,
            damping: e.damping_n_s_m,
            transition: e.transition_mm * 1e-3,
        });
        let cylinder =
            Cylinder::new(self.id.clone(), r.geometry, friction, fluid, connection).and_then(|x| match end_stop {
                Some(e) => x.with_end_stop(e),
                None => Ok(x),
            });
        let unknowns = cylinder.as_ref().ok().map(Cylinder::own_unknowns);
        if let Some(element) = ctx.add(location, boxed(cylinder)) {
            ctx.cylinders.push(MachineCylinder {
                id: self.id.clone(),
                element,
                geometry: r.geometry,
                reference_stroke: r.reference_stroke,
                unknowns,
                stroke_signal: None,
            });
        }
    }
}
