//! `[[payloads]]`: a [`Payload`] element at its node under the structure's
//! gravity, its mass from the rated value, an input in kg (scenario or load
//! cell) or a list of lifts (see `machine/payload.rs`).

use nalgebra::{Matrix3, Vector3};

use super::super::payload::{Lift, PayloadMassSpec, PayloadSpec, lifts_signal};
use super::MachinePayload;
use super::context::BuildContext;
use super::spec::BuildSpec;
use crate::mech::Payload;
use crate::model::{Element, Signal, SignalId};
use crate::units::Dimension;

impl BuildSpec for PayloadSpec {
    const LIST: &'static str = "payloads";

    fn spec_id(&self) -> &str {
        &self.id
    }

    fn build(&self, ctx: &mut BuildContext, location: &str) {
        ctx.faults.positive(location, "rated_mass_kg", self.rated_mass_kg);
        ctx.faults.positive(location, "transfer_s", self.transfer_s);
        let node = ctx.node(location, "node", &self.node);
        let (signal, load_cell_channel) = mass_signal(self, ctx, location);
        let (Some(node), Some(signal)) = (node, signal) else {
            return;
        };
        let g = ctx.d.structure.gravity_m_s2.map_or(Vector3::zeros(), Vector3::from);
        let inertia = Matrix3::from_diagonal(&Vector3::from(self.inertia_kg_m2));
        let payload = Payload::new(&self.id, node.dofs, self.rated_mass_kg, inertia, g, signal)
            .map(|x| Box::new(x) as Box<dyn Element>);
        if ctx.add(location, payload).is_some() {
            ctx.payloads.push(MachinePayload {
                id: self.id.clone(),
                node: self.node.clone(),
                rated_mass_kg: self.rated_mass_kg,
                transfer_s: self.transfer_s,
                mass_signal: signal,
                load_cell_channel,
                estimate: self.estimate,
                dynamic: self.dynamic,
            });
        }
    }
}

/// The signal of the payload's mass in kg, and the load-cell channel that
/// drives it if any.
fn mass_signal(p: &PayloadSpec, ctx: &mut BuildContext, location: &str) -> (Option<SignalId>, Option<String>) {
    match &p.mass {
        PayloadMassSpec::Rated => (
            Some(
                ctx.model
                    .signals
                    .add(format!("{}.mass", p.id), Signal::constant(p.rated_mass_kg)),
            ),
            None,
        ),
        PayloadMassSpec::Input { input } => {
            let found = ctx.machine_input(input).cloned();
            if let Some(m) = &found
                && m.unit.dimension() != Dimension::Mass
            {
                ctx.faults
                    .push(location, format!("mass input \"{input}\" is not in a mass unit (kg)"));
            }
            (ctx.input(location, "mass.input", input), found.and_then(|m| m.channel))
        }
        PayloadMassSpec::Lifts { lifts } => {
            let lifts: Vec<Lift> = lifts.iter().map(Lift::from).collect();
            match lifts_signal(&lifts, p.transfer_s) {
                Ok(s) => (Some(ctx.model.signals.add(format!("{}.mass", p.id), s)), None),
                Err(e) => {
                    ctx.faults.push(location, format!("mass.{e}"));
                    (None, None)
                }
            }
        }
    }
}
