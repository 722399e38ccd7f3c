//! Building a model from a machine description: every id is resolved,
//! every parameter converted to SI and checked, and every fault reported
//! with where it is. Nothing is half built: either the whole machine
//! builds or a list of faults comes back.
//!
//! The stages run in a fixed order (the order of the model's unknowns and
//! elements, which the solver's results depend on): ids, inputs,
//! structure, limit switches, hydraulic nodes and components, cylinders,
//! gravity, payloads, reduced bodies, sliding joints, then hot spots, quantities and
//! sensors. Each spec kind builds itself (`spec::BuildSpec`) against the
//! build context (`context::BuildContext`): its file resolves its
//! references, converts to SI and adds its unknowns and elements, which
//! create their own internal unknowns.
//!
//! A new list of specs in the description (`[[payloads]]`, say) is one file
//! here, `payloads.rs`, with `impl BuildSpec for PayloadSpec` (its `LIST`,
//! `spec_id` and `build`), and one line in [`Machine::build_with`]:
//! `build_all(&mut ctx, &d.payloads);` at the place in the stage order
//! where its unknowns and elements belong. A new hydraulic component is a
//! spec struct with `impl ComponentKind` (in `machine/hydraulics.rs`), one
//! variant of `ComponentSpec` and one line of `each_component!`, and a file
//! in `components/` with its `build`.

mod components;
mod context;
mod cylinder;
mod equivalent_rod;
mod fluid;
mod gravity;
mod hydraulic_nodes;
mod ids;
mod inputs;
mod limit_switches;
mod options;
mod payloads;
mod quantities;
mod reduced_bodies;
mod section;
mod sliding_joints;
mod spec;
mod structural_elements;
mod structure;

use std::collections::HashMap;

use nalgebra::Vector3;

use super::description::MachineDescription;
use super::fault::{Fault, MachineError};
use super::sensor::Sensor;
use crate::coupled::{CylinderGeometry, CylinderUnknowns};
use crate::mech::NodeDofs;
use crate::model::{Model, Signal, SignalId, UnknownId};
use crate::solve::State;
use crate::stress::HotSpot;
use crate::units::Unit;

use context::BuildContext;
pub use options::{BuildOptions, CylinderModel, STROKE_ROD_STIFFENING};
pub(super) use section::shape_si;
use spec::build_all;

/// An input of a built machine.
#[derive(Clone, Debug, PartialEq)]
pub struct MachineInput {
    /// Input id.
    pub id: String,
    /// Unit of its scenario values.
    pub unit: Unit,
    /// The telemetry channel that drives it, if any.
    pub channel: Option<String>,
    /// The model signal.
    pub signal: SignalId,
}

/// A structural node of a built machine.
#[derive(Clone, Debug, PartialEq)]
pub struct StructuralNode {
    /// Node id.
    pub id: String,
    /// Reference position, m.
    pub position: Vector3<f64>,
    /// Its six unknowns.
    pub dofs: NodeDofs,
}

/// A pressure node of a built machine.
#[derive(Clone, Debug, PartialEq)]
pub struct PressureNode {
    /// Node id.
    pub id: String,
    /// The pressure unknown.
    pub unknown: UnknownId,
    /// Held at constant pressure.
    pub tank: bool,
}

/// Where an output quantity comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum QuantitySource {
    /// The value of an unknown.
    Unknown(UnknownId),
    /// Output `index` of element `element` (model element index).
    ElementOutput {
        /// Element index in the model.
        element: usize,
        /// Index into its outputs.
        index: usize,
    },
}

/// A named output quantity with its display unit (`p_V1_bar`, `orifice-7_flow_lpm`).
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// Column name, ending in the unit suffix.
    pub name: String,
    /// Display value = SI value * `scale`.
    pub scale: f64,
    /// Where the value comes from.
    pub source: QuantitySource,
}

/// A machine ready to simulate.
#[derive(Debug)]
pub struct Machine {
    /// The description it was built from.
    pub description: MachineDescription,
    /// The model.
    pub model: Model,
    /// Initial state (reference geometry, initial pressures, consistent volumes).
    pub initial: State,
    /// Inputs, in description order.
    pub inputs: Vec<MachineInput>,
    /// Structural nodes, in description order.
    pub structural_nodes: Vec<StructuralNode>,
    /// Pressure nodes, in description order.
    pub pressure_nodes: Vec<PressureNode>,
    /// Every quantity the machine can report.
    pub quantities: Vec<Quantity>,
    /// Sensors: quantities compared with telemetry channels.
    pub sensors: Vec<Sensor>,
    /// Weld hot spots.
    pub hot_spots: Vec<HotSpot>,
    /// Cylinders, in description order, as the builder resolved them.
    pub cylinders: Vec<MachineCylinder>,
    /// Payloads, in description order.
    pub payloads: Vec<MachinePayload>,
}

/// A payload of a built machine.
#[derive(Clone, Debug, PartialEq)]
pub struct MachinePayload {
    /// Payload id (also the element's name).
    pub id: String,
    /// The structural node carrying it.
    pub node: String,
    /// Rated mass, kg.
    pub rated_mass_kg: f64,
    /// Transfer time of a pick-up or set-down, s.
    pub transfer_s: f64,
    /// The signal giving its mass in kg (replaced by estimated lifts).
    pub mass_signal: SignalId,
    /// The telemetry channel of a load cell that drives the mass, if any.
    pub load_cell_channel: Option<String>,
    /// Estimate its lifts from chamber pressures when no load cell is recorded.
    pub estimate: bool,
    /// Estimate with the balance of the measured motion (see [`super::payload::PayloadSpec::dynamic`]).
    pub dynamic: bool,
}

/// A cylinder of a built machine: what the builder resolved from its spec.
#[derive(Clone, Debug, PartialEq)]
pub struct MachineCylinder {
    /// Cylinder id.
    pub id: String,
    /// Model element index: the [`Cylinder`](crate::coupled::Cylinder), or
    /// with [`CylinderModel::EquivalentRods`] its equivalent rod.
    pub element: usize,
    /// Geometry, SI.
    pub geometry: CylinderGeometry,
    /// Stroke in the reference geometry (node positions), m.
    pub reference_stroke: f64,
    /// The chamber pressures and the bristle deflection (none for an equivalent rod).
    pub unknowns: Option<CylinderUnknowns>,
    /// With [`CylinderModel::StrokeDrivenRods`]: the signal of the stroke's
    /// change from the reference stroke, m, that the rod's length follows.
    pub stroke_signal: Option<SignalId>,
}

impl Machine {
    /// Parses and builds a machine from text.
    pub fn from_text(text: &str, format: super::load::Format) -> Result<Machine, MachineError> {
        Machine::build(MachineDescription::parse(text, format)?)
    }

    /// Parses and builds a machine read from a file (its `extends` may
    /// name a file beside it, see [`MachineDescription::parse_file`]).
    pub fn from_file_text(
        text: &str,
        format: super::load::Format,
        origin: super::FileOrigin<'_>,
    ) -> Result<Machine, MachineError> {
        Machine::build(MachineDescription::parse_file(text, format, origin)?)
    }

    /// Builds the model; every fault is reported at once.
    pub fn build(description: MachineDescription) -> Result<Machine, MachineError> {
        Machine::build_with(description, &BuildOptions::default())
    }

    /// Builds the model with `options` (see [`BuildOptions`]).
    pub fn build_with(description: MachineDescription, options: &BuildOptions) -> Result<Machine, MachineError> {
        let mut ctx = BuildContext::new(&description, *options);
        let d = &description;
        ids::check_ids(&mut ctx);
        inputs::build_inputs(&mut ctx);
        structure::build_structure(&mut ctx);
        if options.cylinders == CylinderModel::Hydraulic {
            build_all(&mut ctx, &d.limit_switches);
            hydraulic_nodes::build_hydraulics(&mut ctx);
            cylinder::build_cylinders(&mut ctx);
        }
        gravity::build_gravity(&mut ctx);
        build_all(&mut ctx, &d.payloads);
        build_all(&mut ctx, &d.reduced_bodies);
        sliding_joints::build_sliding_joints(&mut ctx);
        super::calibration::validate(d, &mut ctx.faults);
        let (quantities, sensors, hot_spots) = quantities::build_reports(&mut ctx);
        let BuildContext {
            model,
            faults,
            machine_inputs,
            structural_nodes,
            pressure_nodes,
            cylinders,
            payloads,
            mut initial_u,
            ..
        } = ctx;
        faults.into_result()?;
        initial_u.resize(model.len(), 0.0);
        let initial = State::at_rest(0.0, initial_u);
        Ok(Machine {
            description,
            model,
            initial,
            inputs: machine_inputs,
            structural_nodes,
            pressure_nodes,
            quantities,
            sensors,
            hot_spots,
            cylinders,
            payloads,
        })
    }

    /// Values of the quantities (display units) at a state.
    pub fn quantity_values(&self, state: &State) -> Vec<f64> {
        let mut cache: HashMap<usize, Vec<f64>> = HashMap::new();
        self.quantities
            .iter()
            .map(|q| {
                let si = match q.source {
                    QuantitySource::Unknown(id) => state.u[id.0],
                    QuantitySource::ElementOutput { element, index } => {
                        let out = cache.entry(element).or_insert_with(|| {
                            self.model
                                .element_outputs(element, state.t, &state.u, &state.v, &state.a)
                        });
                        out[index]
                    }
                };
                si * q.scale
            })
            .collect()
    }

    /// `d q / d theta` of quantity `q` (display units) at a state, given
    /// the state's sensitivities `[du, dv, da]` to `theta`: exact for an
    /// unknown, a central difference of the element's outputs along the
    /// sensitivity for an element output (step `1e-7` of the unknowns'
    /// scales, so the truncation error is about 1e-14 of the curvature).
    pub fn quantity_derivative(&self, q: usize, state: &State, s: [&[f64]; 3]) -> f64 {
        let quantity = &self.quantities[q];
        match quantity.source {
            QuantitySource::Unknown(id) => s[0][id.0] * quantity.scale,
            QuantitySource::ElementOutput { element, index } => {
                let ids = self.model.elements()[element].unknowns();
                let specs = self.model.unknowns.specs();
                let size = ids
                    .iter()
                    .map(|id| (s[0][id.0] / specs[id.0].scale).abs())
                    .fold(0.0f64, f64::max);
                let rates = ids.iter().any(|id| s[1][id.0] != 0.0 || s[2][id.0] != 0.0);
                if size == 0.0 && !rates {
                    return 0.0;
                }
                let eps = 1e-7 / size.max(1e-300).max(if rates { 1.0 } else { 0.0 });
                let moved = |sign: f64| {
                    let mut m = [state.u.clone(), state.v.clone(), state.a.clone()];
                    for id in ids {
                        for k in 0..3 {
                            m[k][id.0] += sign * eps * s[k][id.0];
                        }
                    }
                    self.model.element_outputs(element, state.t, &m[0], &m[1], &m[2])[index]
                };
                (moved(1.0) - moved(-1.0)) / (2.0 * eps) * quantity.scale
            }
        }
    }

    /// The input driven by a telemetry channel, if any.
    pub fn input_for_channel(&self, channel: &str) -> Option<&MachineInput> {
        self.inputs.iter().find(|i| i.channel.as_deref() == Some(channel))
    }

    /// Replaces the scenario of the input driven by `channel` with telemetry
    /// samples (values in the channel's own unit; NaN samples are gaps that
    /// the interpolation bridges).
    pub fn drive_channel(&mut self, channel: &str, time_s: &[f64], values: &[f64]) -> Result<(), Fault> {
        let fault = |message: String| Fault {
            location: format!("channel {channel}"),
            message,
        };
        let Some(input) = self.input_for_channel(channel).cloned() else {
            return Err(fault(format!(
                "machine {} has no input driven by this channel",
                self.description.name
            )));
        };
        let Some((_, unit)) = Unit::split_suffix(channel) else {
            return Err(fault("the name has no unit suffix".into()));
        };
        let (mut t, mut y) = (Vec::new(), Vec::new());
        for (ti, vi) in time_s.iter().zip(values) {
            if vi.is_finite() {
                t.push(*ti);
                y.push(unit.to_si(*vi));
            }
        }
        let signal = Signal::table(t, y, crate::model::Interpolation::Linear).map_err(|e| fault(e.to_string()))?;
        self.model.signals.set(input.signal, signal);
        Ok(())
    }
}
