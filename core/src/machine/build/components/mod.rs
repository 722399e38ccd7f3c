//! Hydraulic components of a description, one file per component (or a
//! small family of them). Every node and input a component refers to is
//! resolved first, so all missing references are reported; then the
//! component's own build function converts its spec to SI and adds its
//! unknowns and element.

mod accumulator;
mod check_valves;
mod directional_valve;
mod line;
mod orifice;
mod pump;
mod relief_valve;

use super::super::hydraulics::{ComponentSpec, each_component};
use super::context::BuildContext;
use super::spec::BuildSpec;
use crate::hyd::orifice::{OrificeLaw, RE_TRANSITION};
use crate::hyd::{EndKind, Fluid, HydError};
use crate::model::{SignalId, UnknownId};

/// The resolved nodes and inputs of a component, in the order its spec lists them.
pub(super) struct Ports {
    nodes: Vec<(UnknownId, EndKind)>,
    inputs: Vec<SignalId>,
}

impl Ports {
    /// The pressure unknown of node `k`.
    fn p(&self, k: usize) -> UnknownId {
        self.nodes[k].0
    }

    /// Node `k` and how a line end sees it.
    fn node(&self, k: usize) -> (UnknownId, EndKind) {
        self.nodes[k]
    }

    /// The first input, if the spec names one.
    fn input(&self) -> Option<SignalId> {
        self.inputs.first().copied()
    }
}

/// Area `pi d^2 / 4` of a diameter given in mm, m^2.
fn area_mm(d_mm: f64) -> f64 {
    std::f64::consts::PI * 0.25 * (d_mm * 1e-3).powi(2)
}

/// The orifice law of a component: discharge coefficient `cd`, hydraulic
/// diameter in mm, laminar-turbulent transition at [`RE_TRANSITION`].
fn law(id: &str, fluid: &Fluid, cd: f64, d_mm: f64) -> Result<OrificeLaw, HydError> {
    OrificeLaw::new(id, fluid, cd, d_mm * 1e-3, RE_TRANSITION)
}

impl BuildSpec for ComponentSpec {
    const LIST: &'static str = "hydraulics.components";

    fn spec_id(&self) -> &str {
        self.id()
    }

    fn location(&self, index: usize) -> String {
        format!("{}[{index}] ({} {})", Self::LIST, self.kind(), self.id())
    }

    fn build(&self, ctx: &mut BuildContext, location: &str) {
        let Some(fluid) = ctx.fluid else { return };
        let nodes: Vec<Option<(UnknownId, EndKind)>> = self
            .nodes()
            .into_iter()
            .map(|(field, id)| ctx.pressure(location, field, id))
            .collect();
        let inputs: Vec<Option<SignalId>> = self
            .inputs()
            .into_iter()
            .map(|(field, id)| ctx.input(location, field, id))
            .collect();
        if nodes.iter().any(Option::is_none) || inputs.iter().any(Option::is_none) {
            return;
        }
        let ports = Ports {
            nodes: nodes.into_iter().flatten().collect(),
            inputs: inputs.into_iter().flatten().collect(),
        };
        each_component!(self, c => c.build(ctx, location, &ports, &fluid))
    }
}
