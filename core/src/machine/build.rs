//! Building a model from a machine description: every id is resolved,
//! every parameter converted to SI and checked, and every fault reported
//! with where it is. Nothing is half built: either the whole machine
//! builds or a list of faults comes back.

use std::collections::{HashMap, HashSet};

use nalgebra::{Matrix3, Vector3};

use super::cylinder::{CylinderSpec, FrictionSpec};
use super::description::MachineDescription;
use super::fault::{Fault, Faults, MachineError};
use super::hydraulics::{ComponentSpec, FluidSpec};
use super::payload::{Lift, PayloadMassSpec, lifts_signal};
use super::sensor::Sensor;
use super::structure::{SectionSpec, ShapeSpec, StructuralElementSpec};
use crate::coupled::{
    Cylinder, CylinderConnection, CylinderGeometry, EndStop, Friction, LimitSwitch, LuGreFriction, SwitchWindow,
    TanhFriction,
};
use crate::hyd::orifice::{OrificeLaw, RE_TRANSITION};
use crate::hyd::smooth::OpeningTable;
use crate::hyd::{
    Accumulator, BulkModulus, Centre, CheckValve, CheckValveParams, CommandDelay, DirectionalValve,
    DirectionalValveParams, EndKind, FixedVolume, Fluid, HydError, InertialOrifice, LineEnd, LineParams,
    LoadHoldingValve, Opening, OpeningCurve, Orifice, PilotReliefParams, PortOpenings, PressureLimit,
    ProportionalValve, Pump, PumpFlow, ReliefValve, ReliefValveParams, SpoolResponse, TransmissionLine,
};
use crate::mech::reduced::{CraigBampton, ReducedBody, add_modal_unknowns};
use crate::mech::{
    BeamOrientation, Gravity, GravityPoint, Hinge, LengthControlledRod, Material, MechError, MomentKind, NodalLoad,
    NodeDofs, OffsetBeam, Payload, PointMass, ReissnerBeam, SectionProperties, SectionShape, ShapedSection,
    TranslationalSpring, add_node,
};
use crate::mech::{SlideFollower, SlidingJoint};
use crate::model::{Element, Field, Model, Order, Prescribed, Signal, SignalId, UnknownId};
use crate::solve::State;
use crate::stress::HotSpot;
use crate::units::Unit;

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
    /// Payloads, in description order.
    pub payloads: Vec<MachinePayload>,
}

/// Display unit for an SI unit name given by an element output.
fn display_unit(si: &str) -> (String, f64) {
    match si {
        "Pa" => ("bar".into(), 1e-5),
        "m3/s" | "m^3/s" => ("lpm".into(), 60_000.0),
        "m" => ("mm".into(), 1e3),
        "m/s" => ("mm_s".into(), 1e3),
        "m3" | "m^3" => ("l".into(), 1e3),
        "N" => ("n".into(), 1.0),
        "N m" | "Nm" => ("n_m".into(), 1.0),
        "rad" => ("deg".into(), 180.0 / std::f64::consts::PI),
        "1" | "" => ("frac".into(), 1.0),
        other => (other.to_ascii_lowercase().replace([' ', '/', '^'], "_"), 1.0),
    }
}

impl Machine {
    /// Parses and builds a machine from text.
    pub fn from_text(text: &str, format: super::load::Format) -> Result<Machine, MachineError> {
        Machine::build(MachineDescription::parse(text, format)?)
    }

    /// Builds the model; every fault is reported at once.
    pub fn build(description: MachineDescription) -> Result<Machine, MachineError> {
        let mut b = Builder {
            d: &description,
            faults: Faults::new(),
            model: Model::new(),
            inputs: HashMap::new(),
            machine_inputs: Vec::new(),
            nodes: HashMap::new(),
            structural_nodes: Vec::new(),
            pressure: HashMap::new(),
            pressure_nodes: Vec::new(),
            initial_u: Vec::new(),
            gravity_points: Vec::new(),
            switches: HashMap::new(),
            payloads: Vec::new(),
        };
        b.check_ids();
        b.inputs();
        b.structure();
        b.limit_switches();
        b.hydraulics();
        b.cylinders();
        b.gravity();
        b.payloads();
        b.reduced_bodies();
        b.sliding_joints();
        unique(
            &mut b.faults,
            "sensors",
            description.sensors.iter().map(|s| s.id.as_str()),
        );
        unique(
            &mut b.faults,
            "hot_spots",
            description.hot_spots.iter().map(|h| h.id.as_str()),
        );
        let hot_spots = super::hot_spot::hot_spots(&description, &b.model, &mut b.faults);
        let quantities = quantities(&b.model, &b.pressure_nodes, &b.structural_nodes);
        let sensors = super::sensor::sensors(&description.sensors, &quantities, &mut b.faults);
        b.faults.into_result()?;
        let Builder {
            model,
            machine_inputs,
            structural_nodes,
            pressure_nodes,
            mut initial_u,
            payloads,
            ..
        } = b;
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

struct Builder<'d> {
    d: &'d MachineDescription,
    faults: Faults,
    model: Model,
    inputs: HashMap<String, SignalId>,
    machine_inputs: Vec<MachineInput>,
    nodes: HashMap<String, usize>,
    structural_nodes: Vec<StructuralNode>,
    pressure: HashMap<String, (UnknownId, bool, bool)>,
    pressure_nodes: Vec<PressureNode>,
    initial_u: Vec<f64>,
    gravity_points: Vec<GravityPoint>,
    switches: HashMap<String, UnknownId>,
    payloads: Vec<MachinePayload>,
}

fn unique<'a>(faults: &mut Faults, list: &str, ids: impl Iterator<Item = &'a str>) {
    let mut seen = HashSet::new();
    for (i, id) in ids.enumerate() {
        if id.is_empty() {
            faults.push(format!("{list}[{i}]"), "id is empty");
        } else if !seen.insert(id) {
            faults.push(
                format!("{list}[{i}] ({id})"),
                format!("id \"{id}\" is used twice in {list}"),
            );
        }
    }
}

impl Builder<'_> {
    fn check_ids(&mut self) {
        let d = self.d;
        unique(&mut self.faults, "inputs", d.inputs.iter().map(|i| i.id.as_str()));
        unique(
            &mut self.faults,
            "structure.nodes",
            d.structure.nodes.iter().map(|n| n.id.as_str()),
        );
        unique(
            &mut self.faults,
            "structure.materials",
            d.structure.materials.iter().map(|m| m.id.as_str()),
        );
        unique(
            &mut self.faults,
            "structure.sections",
            d.structure.sections.iter().map(|s| s.id.as_str()),
        );
        unique(
            &mut self.faults,
            "hydraulics.nodes",
            d.hydraulics.nodes.iter().map(|n| n.id.as_str()),
        );
        // elements and components share one name space: they are model elements
        let names = d
            .structure
            .elements
            .iter()
            .map(|e| e.id())
            .chain(d.hydraulics.components.iter().map(|c| c.id()))
            .chain(d.cylinders.iter().map(|c| c.id.as_str()))
            .chain(d.limit_switches.iter().map(|l| l.id.as_str()))
            .chain(d.payloads.iter().map(|p| p.id.as_str()));
        unique(&mut self.faults, "elements and components", names);
    }

    fn inputs(&mut self) {
        for (i, input) in self.d.inputs.iter().enumerate() {
            let location = format!("inputs[{i}] ({})", input.id);
            if let Some(signal) = input.to_signal(&location, &mut self.faults) {
                let id = self.model.signals.add(input.id.clone(), signal);
                self.inputs.insert(input.id.clone(), id);
                if let Some(unit) = Unit::parse(&input.unit) {
                    self.machine_inputs.push(MachineInput {
                        id: input.id.clone(),
                        unit,
                        channel: input.channel.clone(),
                        signal: id,
                    });
                }
            }
        }
        let mut channels = HashSet::new();
        for (i, input) in self.d.inputs.iter().enumerate() {
            if let Some(c) = &input.channel
                && !channels.insert(c.as_str())
            {
                self.faults.push(
                    format!("inputs[{i}] ({})", input.id),
                    format!("channel \"{c}\" already drives another input"),
                );
            }
        }
    }

    fn input(&mut self, location: &str, field: &str, id: &str) -> Option<SignalId> {
        let found = self.inputs.get(id).copied();
        if found.is_none() {
            self.faults.push(
                location,
                format!("{field} refers to input \"{id}\", which does not exist"),
            );
        }
        found
    }

    fn add(&mut self, location: &str, element: Result<Box<dyn Element>, String>) -> Option<usize> {
        match element {
            Ok(e) => match self.model.add_element(e) {
                Ok(i) => Some(i),
                Err(err) => {
                    self.faults.push(location, err.to_string());
                    None
                }
            },
            Err(message) => {
                self.faults.push(location, message);
                None
            }
        }
    }

    fn set_initial(&mut self, id: UnknownId, value: f64) {
        if self.initial_u.len() <= id.0 {
            self.initial_u.resize(id.0 + 1, 0.0);
        }
        self.initial_u[id.0] = value;
    }

    // ---------------------------------------------------------------- structure

    fn node(&mut self, location: &str, field: &str, id: &str) -> Option<StructuralNode> {
        match self.nodes.get(id) {
            Some(&i) => Some(self.structural_nodes[i].clone()),
            None => {
                self.faults.push(
                    location,
                    format!("{field} refers to node \"{id}\", which does not exist"),
                );
                None
            }
        }
    }

    /// The two end nodes of an element (both looked up, so both faults are reported).
    fn node_pair(&mut self, location: &str, nodes: &[String; 2]) -> (Option<StructuralNode>, Option<StructuralNode>) {
        (
            self.node(location, "nodes[0]", &nodes[0]),
            self.node(location, "nodes[1]", &nodes[1]),
        )
    }

    fn section(&mut self, location: &str, id: &str) -> Option<SectionProperties> {
        let s = &self.d.structure;
        let Some(spec) = s.sections.iter().find(|x| x.id == id) else {
            self.faults.push(
                location,
                format!("section refers to section \"{id}\", which does not exist"),
            );
            return None;
        };
        section_properties(spec, &self.d.structure.materials, &mut self.faults)
    }

    fn structure(&mut self) {
        let s = &self.d.structure;
        for n in &s.nodes {
            let p = Vector3::from(n.position_m);
            if p.iter().any(|x| !x.is_finite()) {
                self.faults
                    .push(format!("structure.nodes ({})", n.id), "position_m must be finite");
            }
            let dofs = add_node(&mut self.model, &n.id, 1e-3, 1e-3);
            self.nodes.insert(n.id.clone(), self.structural_nodes.len());
            self.structural_nodes.push(StructuralNode {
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
                self.faults.push(location.clone(), fault.message.clone());
            }
        }
        for (i, e) in s.elements.iter().enumerate() {
            let location = format!("structure.elements[{i}] ({})", e.id());
            self.structural_element(&location, e);
        }
        for (i, sup) in s.supports.iter().enumerate() {
            let location = format!("structure.supports[{i}]");
            if let Some(node) = self.node(&location, "node", &sup.node) {
                for dof in &sup.fixed {
                    let id = node.dofs.ids()[dof.index()];
                    if let Err(e) = self.model.prescribe(id, Prescribed::Constant(0.0)) {
                        self.faults.push(location.clone(), e.to_string());
                    }
                }
            }
        }
    }

    fn structural_element(&mut self, location: &str, e: &StructuralElementSpec) {
        let mech = |r: Result<Box<dyn Element>, MechError>| r.map_err(|e| e.to_string());
        match e {
            StructuralElementSpec::Beam {
                id,
                nodes,
                section,
                axis2,
            } => {
                let (a, b) = self.node_pair(location, nodes);
                let props = self.section(location, section);
                let (Some(a), Some(b), Some(props)) = (a, b, props) else {
                    return;
                };
                let orientation = orientation(*axis2, b.position - a.position);
                let beam = ReissnerBeam::new(id, [a.dofs, b.dofs], [a.position, b.position], orientation, props);
                if let Ok(beam) = &beam {
                    self.gravity_points.extend(beam.gravity_points());
                }
                self.add(location, mech(beam.map(|x| Box::new(x) as Box<dyn Element>)));
            }
            StructuralElementSpec::OffsetBeam {
                id,
                nodes,
                ends_m,
                section,
                axis2,
            } => {
                let (a, b) = self.node_pair(location, nodes);
                let props = self.section(location, section);
                let (Some(a), Some(b), Some(props)) = (a, b, props) else {
                    return;
                };
                let ends = [Vector3::from(ends_m[0]), Vector3::from(ends_m[1])];
                let orientation = orientation(*axis2, ends[1] - ends[0]);
                let beam = OffsetBeam::new(id, [a.dofs, b.dofs], [a.position, b.position], ends, orientation, props);
                if let Ok(beam) = &beam {
                    self.gravity_points.extend(beam.gravity_points());
                }
                self.add(location, mech(beam.map(|x| Box::new(x) as Box<dyn Element>)));
            }
            StructuralElementSpec::Rod {
                id,
                nodes,
                ea_n,
                mass_kg,
                extension,
            } => {
                let (a, b) = self.node_pair(location, nodes);
                let ext = match extension {
                    Some(x) => match self.input(location, "extension", x) {
                        Some(s) => Some(s),
                        None => return,
                    },
                    None => None,
                };
                let (Some(a), Some(b)) = (a, b) else { return };
                let rod = LengthControlledRod::new(
                    id,
                    [a.dofs.translation, b.dofs.translation],
                    [a.position, b.position],
                    *ea_n,
                    *mass_kg,
                    ext,
                );
                if let Ok(rod) = &rod {
                    self.gravity_points.extend(rod.gravity_points());
                }
                self.add(location, mech(rod.map(|x| Box::new(x) as Box<dyn Element>)));
            }
            StructuralElementSpec::Spring {
                id,
                nodes,
                stiffness_n_m,
                damping_n_s_m,
            } => {
                let (a, b) = self.node_pair(location, nodes);
                let (Some(a), Some(b)) = (a, b) else { return };
                let spring = TranslationalSpring::new(
                    id,
                    [a.dofs.translation, b.dofs.translation],
                    Vector3::from(*stiffness_n_m),
                    Vector3::from(*damping_n_s_m),
                );
                self.add(location, mech(spring.map(|x| Box::new(x) as Box<dyn Element>)));
            }
            StructuralElementSpec::Hinge {
                id,
                nodes,
                axis,
                translation_stiffness_n_m,
                tilt_stiffness_n_m_rad,
                axial_stiffness_n_m_rad,
            } => {
                let (a, b) = self.node_pair(location, nodes);
                let (Some(a), Some(b)) = (a, b) else { return };
                let hinge = Hinge::new(
                    id,
                    [a.dofs, b.dofs],
                    [a.position, b.position],
                    Vector3::from(*axis),
                    *translation_stiffness_n_m,
                    *tilt_stiffness_n_m_rad,
                    *axial_stiffness_n_m_rad,
                );
                self.add(location, mech(hinge.map(|x| Box::new(x) as Box<dyn Element>)));
            }
            StructuralElementSpec::Mass {
                id,
                node,
                mass_kg,
                inertia_kg_m2,
            } => {
                let Some(n) = self.node(location, "node", node) else {
                    return;
                };
                let inertia = Matrix3::from_diagonal(&Vector3::from(*inertia_kg_m2));
                let mass = PointMass::new(id, n.dofs, *mass_kg, inertia);
                if let Ok(m) = &mass {
                    self.gravity_points.push(m.gravity_point());
                }
                self.add(location, mech(mass.map(|x| Box::new(x) as Box<dyn Element>)));
            }
            StructuralElementSpec::Load {
                id,
                node,
                force_n,
                moment_n_m,
                scale,
            } => {
                let n = self.node(location, "node", node);
                let sig = match scale {
                    Some(x) => match self.input(location, "scale", x) {
                        Some(s) => Some(s),
                        None => return,
                    },
                    None => None,
                };
                let Some(n) = n else { return };
                let load = NodalLoad::new(
                    id,
                    n.dofs,
                    Vector3::from(*force_n),
                    Vector3::from(*moment_n_m),
                    MomentKind::Spatial,
                    sig,
                );
                self.add(location, mech(load.map(|x| Box::new(x) as Box<dyn Element>)));
            }
        }
    }

    fn gravity(&mut self) {
        let Some(g) = self.d.structure.gravity_m_s2 else { return };
        let g = Vector3::from(g);
        if g.iter().any(|x| !x.is_finite()) {
            self.faults.push("structure.gravity_m_s2", "must be finite");
            return;
        }
        if self.gravity_points.is_empty() {
            return;
        }
        // one gravity element per node: each stays a small dense block
        // (one element over every mass point would couple all nodes in one
        // local matrix that every evaluation clears and scatters)
        let points = std::mem::take(&mut self.gravity_points);
        let mut groups: Vec<(UnknownId, Vec<GravityPoint>)> = Vec::new();
        for p in points {
            match groups.iter_mut().find(|(id, _)| *id == p.translation[0]) {
                Some((_, list)) => list.push(p),
                None => groups.push((p.translation[0], vec![p])),
            }
        }
        for (first, list) in groups {
            let node = self
                .structural_nodes
                .iter()
                .find(|n| n.dofs.translation[0] == first)
                .map_or_else(|| format!("{}", first.0), |n| n.id.clone());
            let gravity = Gravity::new(format!("gravity.{node}"), g, None, &list).map_err(|e| e.to_string());
            self.add(
                "structure.gravity_m_s2",
                gravity.map(|x| Box::new(x) as Box<dyn Element>),
            );
        }
    }

    fn payloads(&mut self) {
        let g = self.d.structure.gravity_m_s2.map_or(Vector3::zeros(), Vector3::from);
        for (i, p) in self.d.payloads.iter().enumerate() {
            let location = format!("payloads[{i}] ({})", p.id);
            self.faults.positive(&location, "rated_mass_kg", p.rated_mass_kg);
            self.faults.positive(&location, "transfer_s", p.transfer_s);
            let node = self.node(&location, "node", &p.node);
            let (signal, load_cell_channel) = match &p.mass {
                PayloadMassSpec::Rated => (
                    Some(
                        self.model
                            .signals
                            .add(format!("{}.mass", p.id), Signal::constant(p.rated_mass_kg)),
                    ),
                    None,
                ),
                PayloadMassSpec::Input { input } => {
                    let found = self.machine_inputs.iter().find(|m| &m.id == input).cloned();
                    if let Some(m) = &found
                        && m.unit.dimension() != crate::units::Dimension::Mass
                    {
                        self.faults.push(
                            location.clone(),
                            format!("mass input \"{input}\" is not in a mass unit (kg)"),
                        );
                    }
                    (
                        self.input(&location, "mass.input", input),
                        found.and_then(|m| m.channel),
                    )
                }
                PayloadMassSpec::Lifts { lifts } => {
                    let lifts: Vec<Lift> = lifts.iter().map(Lift::from).collect();
                    match lifts_signal(&lifts, p.transfer_s) {
                        Ok(s) => (Some(self.model.signals.add(format!("{}.mass", p.id), s)), None),
                        Err(e) => {
                            self.faults.push(location.clone(), format!("mass.{e}"));
                            (None, None)
                        }
                    }
                }
            };
            let (Some(node), Some(signal)) = (node, signal) else {
                continue;
            };
            let inertia = Matrix3::from_diagonal(&Vector3::from(p.inertia_kg_m2));
            let payload = Payload::new(&p.id, node.dofs, p.rated_mass_kg, inertia, g, signal)
                .map(|x| Box::new(x) as Box<dyn Element>)
                .map_err(|e| e.to_string());
            if self.add(&location, payload).is_some() {
                self.payloads.push(MachinePayload {
                    id: p.id.clone(),
                    node: p.node.clone(),
                    rated_mass_kg: p.rated_mass_kg,
                    transfer_s: p.transfer_s,
                    mass_signal: signal,
                    load_cell_channel,
                    estimate: p.estimate,
                });
            }
        }
    }

    // --------------------------------------------------------------- hydraulics

    fn fluid(&mut self) -> Option<Fluid> {
        let Some(f) = &self.d.fluid else {
            self.faults
                .push("fluid", "the machine has a hydraulic circuit but no fluid is given");
            return None;
        };
        match fluid(f) {
            Ok(fl) => Some(fl),
            Err(e) => {
                self.faults.push("fluid", e.to_string());
                None
            }
        }
    }

    fn pressure(&mut self, location: &str, field: &str, id: &str) -> Option<(UnknownId, EndKind)> {
        match self.pressure.get(id) {
            Some(&(u, has_volume, tank)) => Some((
                u,
                if has_volume || tank {
                    EndKind::Volume
                } else {
                    EndKind::Orifice
                },
            )),
            None => {
                self.faults.push(
                    location,
                    format!("{field} refers to hydraulic node \"{id}\", which does not exist"),
                );
                None
            }
        }
    }

    fn hydraulics(&mut self) {
        let h = &self.d.hydraulics;
        if h.nodes.is_empty() && h.components.is_empty() {
            return;
        }
        let Some(fluid) = self.fluid() else { return };
        for (i, n) in h.nodes.iter().enumerate() {
            let location = format!("hydraulics.nodes[{i}] ({})", n.id);
            self.faults.non_negative(&location, "volume_l", n.volume_l);
            self.faults
                .finite(&location, "initial_pressure_bar", n.initial_pressure_bar);
            let is_chamber = self
                .d
                .cylinders
                .iter()
                .any(|c| c.chamber_a == n.id || c.chamber_b == n.id);
            let has_volume = n.volume_l > 0.0 || is_chamber;
            let order = if has_volume || n.tank {
                Order::First
            } else {
                Order::Algebraic
            };
            let u = self
                .model
                .unknowns
                .add(format!("p_{}", n.id), order, Field::Pressure, 1e6);
            let p0 = Unit::Bar.to_si(n.initial_pressure_bar);
            self.set_initial(u, p0);
            self.pressure.insert(n.id.clone(), (u, has_volume, n.tank));
            self.pressure_nodes.push(PressureNode {
                id: n.id.clone(),
                unknown: u,
                tank: n.tank,
            });
            if let Some(input) = &n.pressure_input {
                if n.tank {
                    self.faults
                        .push(location.clone(), "a tank cannot also follow pressure_input");
                }
                let unit_ok = self
                    .machine_inputs
                    .iter()
                    .find(|i| &i.id == input)
                    .is_none_or(|i| i.unit.dimension() == crate::units::Dimension::Pressure);
                if !unit_ok {
                    self.faults.push(
                        location.clone(),
                        format!("pressure_input \"{input}\" is not in a pressure unit (bar, MPa, ...)"),
                    );
                }
                if let Some(signal) = self.input(&location, "pressure_input", input) {
                    let p_start = self.model.signals.value(signal, 0.0);
                    self.set_initial(u, p_start);
                    if let Err(e) = self.model.prescribe(u, Prescribed::Signal(signal)) {
                        self.faults.push(location.clone(), e.to_string());
                    }
                }
            }
            if n.tank {
                if let Err(e) = self.model.prescribe(u, Prescribed::Constant(p0)) {
                    self.faults.push(location.clone(), e.to_string());
                }
            } else if n.volume_l > 0.0 {
                let v = FixedVolume::new(format!("{}.volume", n.id), u, Unit::Litre.to_si(n.volume_l), fluid);
                self.add(
                    &location,
                    v.map(|x| Box::new(x) as Box<dyn Element>).map_err(|e| e.to_string()),
                );
            }
        }
        for (i, c) in h.components.iter().enumerate() {
            let location = format!("hydraulics.components[{i}] ({} {})", c.kind(), c.id());
            self.component(&location, c, &fluid);
        }
    }

    fn cylinders(&mut self) {
        if self.d.cylinders.is_empty() {
            return;
        }
        let Some(fluid) = self.fluid() else { return };
        for (i, c) in self.d.cylinders.iter().enumerate() {
            let location = format!("cylinders[{i}] ({})", c.id);
            self.cylinder(&location, c, &fluid);
        }
    }

    fn cylinder(&mut self, location: &str, c: &CylinderSpec, fluid: &Fluid) {
        let cap = self.node(location, "cap_node", &c.cap_node);
        let rod = self.node(location, "rod_node", &c.rod_node);
        let a = self.pressure(location, "chamber_a", &c.chamber_a);
        let b = self.pressure(location, "chamber_b", &c.chamber_b);
        if c.chamber_a == c.chamber_b {
            self.faults
                .push(location, "chamber_a and chamber_b must be different nodes");
            return;
        }
        let (Some(cap), Some(rod), Some((pa, _)), Some((pb, _))) = (cap, rod, a, b) else {
            return;
        };
        let per_bar = |k: f64| k / 1e5;
        let friction = match c.friction {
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
        };
        let stroke = c.stroke_mm * 1e-3;
        let geometry = CylinderGeometry {
            piston_diameter: c.piston_diameter_mm * 1e-3,
            rod_diameter: c.rod_diameter_mm * 1e-3,
            stroke,
            dead_volume_a: Unit::Litre.to_si(c.dead_volume_a_l),
            dead_volume_b: Unit::Litre.to_si(c.dead_volume_b_l),
            length_at_zero_stroke: length_at_zero_stroke(c, &cap, &rod),
        };
        // the bristle deflection's natural size is its largest steady value
        // F_S / k0 (the deflection that carries the static friction)
        let bristle = match &friction {
            Friction::LuGre(l) => {
                let z_static = l.static_force / l.bristle_stiffness;
                let scale = if z_static.is_finite() && z_static > 0.0 {
                    z_static
                } else {
                    1e-5
                };
                Some(
                    self.model
                        .unknowns
                        .add(format!("{}.z", c.id), Order::First, Field::Internal, scale),
                )
            }
            _ => None,
        };
        let connection = CylinderConnection {
            cap_position: cap.position.into(),
            rod_position: rod.position.into(),
            cap: cap.dofs.translation,
            rod: rod.dofs.translation,
            pressure_a: pa,
            pressure_b: pb,
            bristle,
        };
        let end_stop = c.end_stop.as_ref().map(|e| EndStop {
            stiffness: e.stiffness_n_m,
            damping: e.damping_n_s_m,
            transition: e.transition_mm * 1e-3,
        });
        let cylinder = Cylinder::new(c.id.clone(), geometry, friction, *fluid, connection)
            .and_then(|x| match end_stop {
                Some(e) => x.with_end_stop(e),
                None => Ok(x),
            })
            .map(|x| Box::new(x) as Box<dyn Element>)
            .map_err(|e| e.to_string());
        self.add(location, cylinder);
    }

    fn component(&mut self, location: &str, c: &ComponentSpec, fluid: &Fluid) {
        // resolve every node and input first, so all missing references are reported
        let nodes: Vec<Option<(UnknownId, EndKind)>> = c
            .nodes()
            .into_iter()
            .map(|(field, id)| self.pressure(location, field, id))
            .collect();
        let inputs: Vec<Option<SignalId>> = c
            .inputs()
            .into_iter()
            .map(|(field, id)| self.input(location, field, id))
            .collect();
        if nodes.iter().any(Option::is_none) || inputs.iter().any(Option::is_none) {
            return;
        }
        let nodes: Vec<(UnknownId, EndKind)> = nodes.into_iter().flatten().collect();
        let inputs: Vec<SignalId> = inputs.into_iter().flatten().collect();
        let switch = match c {
            ComponentSpec::Orifice {
                switch: Some(sw),
                opening,
                closed_when_on,
                ..
            } => {
                if opening.is_some() {
                    self.faults.push(location, "give either opening or switch, not both");
                    return;
                }
                match self.switches.get(sw) {
                    Some(&state) => Some((state, *closed_when_on)),
                    None => {
                        self.faults.push(
                            location,
                            format!("switch refers to limit switch \"{sw}\", which does not exist"),
                        );
                        return;
                    }
                }
            }
            _ => None,
        };
        let p = |k: usize| nodes[k].0;
        let area = |d_mm: f64| std::f64::consts::PI * 0.25 * (d_mm * 1e-3).powi(2);
        let law = |cd: f64, d_mm: f64| OrificeLaw::new(c.id(), fluid, cd, d_mm * 1e-3, RE_TRANSITION);
        let name = c.id().to_string();
        let hyd = |r: Result<Box<dyn Element>, HydError>| r.map_err(|e| e.to_string());
        let element: Result<Box<dyn Element>, String> = match c {
            ComponentSpec::Pump {
                flow_lpm,
                leakage_lpm_per_bar,
                limit_bar,
                limit_band_bar,
                ..
            } => {
                let flow = match inputs.first() {
                    Some(s) => PumpFlow::Signal(*s),
                    None => PumpFlow::Constant(Unit::LitrePerMinute.to_si(*flow_lpm)),
                };
                let limit = limit_bar.map(|l| PressureLimit {
                    pressure: Unit::Bar.to_si(l),
                    band: Unit::Bar.to_si(limit_band_bar.unwrap_or(5.0)),
                });
                let leakage = Unit::LitrePerMinute.to_si(*leakage_lpm_per_bar) / 1e5;
                hyd(Pump::new(name, p(0), p(1), flow, leakage, limit).map(|x| Box::new(x) as Box<dyn Element>))
            }
            ComponentSpec::Orifice {
                diameter_mm,
                discharge_coefficient,
                ..
            } => {
                let opening = match (inputs.first(), switch) {
                    (Some(s), _) => Ok(Opening::Signal {
                        signal: *s,
                        max_area: area(*diameter_mm),
                    }),
                    (None, Some((state, closed_when_on))) => {
                        let y = if closed_when_on { vec![1.0, 0.0] } else { vec![0.0, 1.0] };
                        OpeningTable::new(&name, vec![0.0, 1.0], y).map(|t| Opening::Spool {
                            spool: state,
                            curve: OpeningCurve::Table(t),
                            max_area: area(*diameter_mm),
                            leakage: SWITCHED_LEAKAGE * area(*diameter_mm),
                        })
                    }
                    (None, None) => Ok(Opening::Fixed(area(*diameter_mm))),
                };
                hyd(law(*discharge_coefficient, *diameter_mm)
                    .and_then(|l| Orifice::new(name, p(0), p(1), l, opening?))
                    .map(|x| Box::new(x) as Box<dyn Element>))
            }
            ComponentSpec::InertialOrifice {
                diameter_mm,
                length_mm,
                discharge_coefficient,
                ..
            } => {
                let q = self
                    .model
                    .unknowns
                    .add(format!("{name}.q"), Order::First, Field::Flow, 1e-4);
                let length = length_mm.unwrap_or(*diameter_mm) * 1e-3;
                hyd(InertialOrifice::new(
                    name,
                    p(0),
                    p(1),
                    q,
                    area(*diameter_mm),
                    length,
                    *discharge_coefficient,
                    fluid,
                )
                .map(|x| Box::new(x) as Box<dyn Element>))
            }
            ComponentSpec::Line {
                length_m,
                inner_diameter_mm,
                modes,
                window,
                ..
            } => {
                let params = LineParams {
                    length: *length_m,
                    radius: 0.5e-3 * inner_diameter_mm,
                    modes: *modes,
                    window: *window,
                };
                let end = |k: usize| LineEnd {
                    node: nodes[k].0,
                    kind: nodes[k].1,
                };
                hyd(
                    TransmissionLine::new(name, &mut self.model.unknowns, params, fluid, end(0), end(1))
                        .map(|x| Box::new(x) as Box<dyn Element>),
                )
            }
            ComponentSpec::DirectionalValve {
                path_diameters_mm,
                discharge_coefficient,
                leakage_diameter_mm,
                overlap,
                fillet,
                opening_tables,
                open_centre_diameter_mm,
                spool,
                ..
            } => {
                let x = self
                    .model
                    .unknowns
                    .add(format!("{name}.spool_x"), Order::First, Field::Spool, 1.0);
                let v = self
                    .model
                    .unknowns
                    .add(format!("{name}.spool_v"), Order::First, Field::Spool, 10.0);
                let delay_states: Vec<UnknownId> = (0..spool.pade_order.unwrap_or(0).min(2))
                    .map(|k| {
                        self.model
                            .unknowns
                            .add(format!("{name}.delay_{k}"), Order::First, Field::Spool, 0.1)
                    })
                    .collect();
                let openings = match opening_tables {
                    None => Ok(PortOpenings::Geometry {
                        overlap: *overlap,
                        fillet: *fillet,
                    }),
                    Some(t) => {
                        let table = |pts: &Vec<[f64; 2]>, path: &str| {
                            OpeningTable::new(
                                &format!("{name} opening_tables.{path}"),
                                pts.iter().map(|q| q[0]).collect(),
                                pts.iter().map(|q| q[1]).collect(),
                            )
                            .map(Box::new)
                        };
                        (|| {
                            Ok::<_, HydError>(PortOpenings::Tables {
                                pa: table(&t.pa, "pa")?,
                                bt: table(&t.bt, "bt")?,
                                pb: table(&t.pb, "pb")?,
                                at: table(&t.at, "at")?,
                            })
                        })()
                    }
                };
                let centre = match open_centre_diameter_mm {
                    Some(d) => Centre::Open {
                        area: area(*d),
                        travel: 0.2,
                    },
                    None => Centre::Closed,
                };
                let response = SpoolResponse {
                    omega: 2.0 * std::f64::consts::PI * spool.natural_frequency_hz,
                    zeta: spool.damping_ratio,
                    delay: spool.delay_ms * 1e-3,
                    min: spool.min,
                    max: spool.max,
                };
                let d_law = path_diameters_mm.iter().copied().fold(0.0, f64::max);
                hyd(openings.and_then(|openings| {
                    let params = DirectionalValveParams {
                        law: law(*discharge_coefficient, d_law)?,
                        areas: path_diameters_mm.map(area),
                        leakage: area(*leakage_diameter_mm),
                        openings,
                        centre,
                        spool: response,
                    };
                    let ports = [p(0), p(1), p(2), p(3)];
                    match spool.pade_order {
                        None => DirectionalValve::new(name, ports, [x, v], inputs[0], params)
                            .map(|x| Box::new(x) as Box<dyn Element>),
                        Some(order) => ProportionalValve::new(
                            name.clone(),
                            ports,
                            [x, v],
                            &delay_states,
                            inputs[0],
                            params,
                            CommandDelay::Pade(order),
                        )
                        .map(|x| Box::new(x) as Box<dyn Element>),
                    }
                }))
            }
            ComponentSpec::ReliefValve {
                setting_bar,
                rated_flow_lpm,
                spool_diameter_mm,
                port_diameter_mm,
                spool_mass_kg,
                spring_n_mm,
                damping_n_s_m,
                ..
            } => {
                let x = self
                    .model
                    .unknowns
                    .add(format!("{name}.spool_x"), Order::First, Field::Spool, 1e-3);
                let v = self
                    .model
                    .unknowns
                    .add(format!("{name}.spool_v"), Order::First, Field::Spool, 1e-1);
                hyd(law(0.611, *port_diameter_mm).and_then(|law| {
                    let mut params = ReliefValveParams {
                        mass: *spool_mass_kg,
                        damping: *damping_n_s_m,
                        spring: spring_n_mm * 1e3,
                        area_inlet: area(*spool_diameter_mm),
                        area_outlet: area(*spool_diameter_mm),
                        opening_pressure: 0.0,
                        full_stroke: port_diameter_mm * 1e-3,
                        max_area: area(*port_diameter_mm),
                        leakage: 1e-12,
                        law,
                    };
                    params.opening_pressure = params.opening_pressure_for(
                        Unit::Bar.to_si(*setting_bar),
                        Unit::LitrePerMinute.to_si(*rated_flow_lpm),
                    );
                    // start the spool where the initial inlet pressure balances its spring
                    let p_in = self.initial_u.get(p(0).0).copied().unwrap_or(0.0);
                    self.set_initial(x, (p_in * params.area_inlet / params.spring).max(0.0));
                    ReliefValve::new(name, p(0), p(1), x, v, params).map(|x| Box::new(x) as Box<dyn Element>)
                }))
            }
            ComponentSpec::CheckValve {
                crack_bar,
                open_band_bar,
                diameter_mm,
                ..
            } => hyd(law(0.611, *diameter_mm).and_then(|law| {
                let params = CheckValveParams {
                    crack_pressure: Unit::Bar.to_si(*crack_bar),
                    open_band: Unit::Bar.to_si(*open_band_bar),
                    max_area: area(*diameter_mm),
                    leakage: 1e-12,
                    law,
                };
                CheckValve::new(name, p(0), p(1), params).map(|x| Box::new(x) as Box<dyn Element>)
            })),
            ComponentSpec::LoadHoldingValve {
                setting_bar,
                pilot_ratio,
                open_band_bar,
                diameter_mm,
                check_crack_bar,
                ..
            } => hyd(law(0.611, *diameter_mm).and_then(|law| {
                let check = CheckValveParams {
                    crack_pressure: Unit::Bar.to_si(*check_crack_bar),
                    open_band: Unit::Bar.to_si(1.0),
                    max_area: area(*diameter_mm),
                    leakage: 1e-12,
                    law,
                };
                let relief = PilotReliefParams {
                    setting: Unit::Bar.to_si(*setting_bar),
                    pilot_ratio: *pilot_ratio,
                    open_band: Unit::Bar.to_si(*open_band_bar),
                    max_area: area(*diameter_mm),
                    leakage: 1e-12,
                    law,
                };
                LoadHoldingValve::new(name, p(0), p(1), p(2), check, relief).map(|x| Box::new(x) as Box<dyn Element>)
            })),
            ComponentSpec::Accumulator {
                volume_l,
                precharge_bar,
                polytropic_exponent,
                ..
            } => {
                let volume = Unit::Litre.to_si(*volume_l);
                let vf = self.model.unknowns.add(
                    format!("{name}.fluid_volume"),
                    Order::First,
                    Field::Internal,
                    0.1 * volume.max(1e-9),
                );
                let acc = Accumulator::new(
                    name,
                    p(0),
                    vf,
                    volume,
                    Unit::Bar.to_si(*precharge_bar),
                    *polytropic_exponent,
                );
                if let Ok(a) = &acc {
                    let p0 = self.initial_u.get(p(0).0).copied().unwrap_or(0.0);
                    let v0 = a.fluid_volume(p0).0;
                    self.set_initial(vf, v0);
                }
                hyd(acc.map(|x| Box::new(x) as Box<dyn Element>))
            }
        };
        self.add(location, element);
    }
}

/// The section axis-2 hint: given, or global z (global y for members along z).
fn orientation(axis2: Option<[f64; 3]>, chord: Vector3<f64>) -> BeamOrientation {
    let hint = match axis2 {
        Some(a) => Vector3::from(a),
        None => {
            let t = chord.normalize();
            if t.z.abs() > 0.9 { Vector3::y() } else { Vector3::z() }
        }
    };
    BeamOrientation::Auxiliary(hint)
}

fn fluid(f: &FluidSpec) -> Result<Fluid, HydError> {
    let oil = f.bulk_modulus_mpa * 1e6;
    let bulk = if f.air_fraction > 0.0 {
        BulkModulus::EntrainedAir {
            oil,
            air_fraction: f.air_fraction,
            kappa: 1.4,
        }
    } else {
        BulkModulus::Constant(oil)
    };
    Fluid::new(f.density_kg_m3, bulk, f.viscosity_cst * 1e-6)
}

fn section_properties(
    spec: &SectionSpec,
    materials: &[super::structure::MaterialSpec],
    faults: &mut Faults,
) -> Option<SectionProperties> {
    let location = format!("section {}", spec.id);
    match (&spec.geometry, &spec.material, &spec.properties) {
        (Some(shape), Some(material), None) => {
            let Some(m) = materials.iter().find(|m| &m.id == material) else {
                faults.push(location, format!("material \"{material}\" does not exist"));
                return None;
            };
            let mat = Material {
                e: m.youngs_modulus_gpa * 1e9,
                nu: m.poisson_ratio,
                rho: m.density_kg_m3,
            };
            match ShapedSection::new(&spec.id, shape_si(shape), mat) {
                Ok(s) => Some(s.properties()),
                Err(e) => {
                    faults.push(location, e.to_string());
                    None
                }
            }
        }
        (None, None, Some(p)) => {
            let props = SectionProperties {
                ea: p.ea_n,
                ga2: p.ga2_n,
                ga3: p.ga3_n,
                gj: p.gj_n_m2,
                ei2: p.ei2_n_m2,
                ei3: p.ei3_n_m2,
                rho_a: p.rho_a_kg_m,
                rho_j2: p.rho_j2_kg_m,
                rho_j3: p.rho_j3_kg_m,
            };
            match props.validate(&spec.id) {
                Ok(()) => Some(props),
                Err(e) => {
                    faults.push(location, e.to_string());
                    None
                }
            }
        }
        _ => {
            faults.push(
                location,
                "give either geometry and material, or properties (and not both)",
            );
            None
        }
    }
}

pub(super) fn shape_si(s: &ShapeSpec) -> SectionShape {
    let m = |x: f64| x * 1e-3;
    match *s {
        ShapeSpec::SolidRectangle { width_mm, height_mm } => SectionShape::SolidRectangle {
            width: m(width_mm),
            height: m(height_mm),
        },
        ShapeSpec::SolidCircle { diameter_mm } => SectionShape::SolidCircle {
            diameter: m(diameter_mm),
        },
        ShapeSpec::CircularTube {
            outer_diameter_mm,
            wall_mm,
        } => SectionShape::CircularTube {
            outer_diameter: m(outer_diameter_mm),
            wall: m(wall_mm),
        },
        ShapeSpec::RectangularTube {
            width_mm,
            height_mm,
            wall_mm,
        } => SectionShape::RectangularTube {
            width: m(width_mm),
            height: m(height_mm),
            wall: m(wall_mm),
        },
        ShapeSpec::ISection {
            height_mm,
            flange_width_mm,
            web_mm,
            flange_mm,
        } => SectionShape::ISection {
            height: m(height_mm),
            flange_width: m(flange_width_mm),
            web: m(web_mm),
            flange: m(flange_mm),
        },
    }
}

/// Every reportable quantity: pressures of the non-tank nodes, displacements
/// of structural nodes, and every element output.
fn quantities(model: &Model, pressure: &[PressureNode], nodes: &[StructuralNode]) -> Vec<Quantity> {
    let mut q = Vec::new();
    for p in pressure.iter().filter(|p| !p.tank) {
        q.push(Quantity {
            name: format!("p_{}_bar", p.id),
            scale: 1e-5,
            source: QuantitySource::Unknown(p.unknown),
        });
    }
    for n in nodes {
        for (k, axis) in ["ux", "uy", "uz"].iter().enumerate() {
            q.push(Quantity {
                name: format!("{}_{axis}_mm", n.id),
                scale: 1e3,
                source: QuantitySource::Unknown(n.dofs.translation[k]),
            });
        }
    }
    for (e, el) in model.elements().iter().enumerate() {
        for (index, spec) in el.output_specs().iter().enumerate() {
            let (suffix, scale) = display_unit(spec.unit);
            q.push(Quantity {
                name: format!("{}_{}_{suffix}", el.name(), spec.name),
                scale,
                source: QuantitySource::ElementOutput { element: e, index },
            });
        }
    }
    q
}

// ----------------------------------------------- reduced bodies, sliding joints

impl Builder<'_> {
    fn reduced_bodies(&mut self) {
        let d = self.d;
        let gravity = d.structure.gravity_m_s2.map_or(Vector3::zeros(), Vector3::from);
        for (i, r) in d.reduced_bodies.iter().enumerate() {
            let location = format!("reduced_bodies[{i}] ({})", r.id);
            let interface: Vec<Option<StructuralNode>> = r
                .interface
                .iter()
                .enumerate()
                .map(|(k, id)| self.node(&location, &format!("interface[{k}]"), id))
                .collect();
            let Some(interface) = interface.into_iter().collect::<Option<Vec<_>>>() else {
                continue;
            };
            let positions: Vec<Vector3<f64>> = interface.iter().map(|n| n.position).collect();
            let mut faults = Faults::new();
            let sub = r.substructure(&location, &positions, |s| self.section(&location, s), &mut faults);
            for f in faults.as_slice() {
                self.faults.push(f.location.clone(), f.message.clone());
            }
            let Some(sub) = sub else { continue };
            let reduction = match CraigBampton::new(sub, r.modes) {
                Ok(c) => c,
                Err(e) => {
                    self.faults.push(location, e.to_string());
                    continue;
                }
            };
            let modal = add_modal_unknowns(&mut self.model, &r.id, r.modes, 1e-3);
            let dofs: Vec<NodeDofs> = interface.iter().map(|n| n.dofs).collect();
            let body = ReducedBody::new(r.id.clone(), reduction, &dofs, &modal, gravity, r.damping_ratio)
                .map(|b| Box::new(b) as Box<dyn Element>)
                .map_err(|e| e.to_string());
            self.add(&location, body);
        }
    }

    fn sliding_joints(&mut self) {
        let d = self.d;
        let mut slides: HashMap<&str, UnknownId> = HashMap::new();
        for (i, j) in d.sliding_joints.iter().enumerate() {
            let location = format!("sliding_joints[{i}] ({})", j.id);
            let (a, b) = self.node_pair(&location, &j.nodes);
            let signal = match &j.slide {
                Some(id) => match self.input(&location, "slide", id) {
                    Some(s) => Some(s),
                    None => continue,
                },
                None => None,
            };
            let (Some(a), Some(b)) = (a, b) else { continue };
            let slide = self
                .model
                .unknowns
                .add(format!("{}.s", j.id), Order::Algebraic, Field::Displacement, 1e-3);
            let joint = SlidingJoint::new(
                j.id.clone(),
                [a.dofs, b.dofs],
                [a.position, b.position],
                Vector3::from(j.axis),
                slide,
                j.translation_stiffness_n_m,
                j.rotation_stiffness_n_m_rad,
            )
            .map(|x| Box::new(x) as Box<dyn Element>)
            .map_err(|e| e.to_string());
            if self.add(&location, joint).is_some() {
                slides.insert(j.id.as_str(), slide);
                if let Some(s) = signal
                    && let Err(e) = self.model.prescribe(slide, Prescribed::Signal(s))
                {
                    self.faults.push(location, e.to_string());
                }
            }
        }
        for (i, j) in d.sliding_joints.iter().enumerate() {
            let Some(leader) = &j.follows else { continue };
            let location = format!("sliding_joints[{i}] ({})", j.id);
            if j.slide.is_some() {
                self.faults
                    .push(&location, "a joint cannot both follow another joint and a slide input");
                continue;
            }
            if leader == &j.id {
                self.faults.push(&location, "a joint cannot follow itself");
                continue;
            }
            let Some(&lead) = slides.get(leader.as_str()) else {
                self.faults.push(
                    &location,
                    format!("follows refers to sliding joint \"{leader}\", which does not exist"),
                );
                continue;
            };
            let Some(&own) = slides.get(j.id.as_str()) else {
                continue;
            };
            let follower = SlideFollower::new(
                format!("{}.follow", j.id),
                lead,
                own,
                j.follow_stiffness_n_m,
                j.follow_ratio,
            )
            .map(|x| Box::new(x) as Box<dyn Element>)
            .map_err(|e| e.to_string());
            self.add(&location, follower);
        }
    }
}

// ------------------------------------------------------------- limit switches

/// Area of a switched-off path relative to its full opening (keeps the
/// closed path's pressure-flow relation regular).
const SWITCHED_LEAKAGE: f64 = 1e-6;

/// Pin-to-pin length of a cylinder at zero stroke: the reference length
/// minus the reference stroke (default: half the stroke).
fn length_at_zero_stroke(c: &CylinderSpec, cap: &StructuralNode, rod: &StructuralNode) -> f64 {
    let reference_stroke = c.reference_stroke_mm.map_or(0.5 * c.stroke_mm, |s| s) * 1e-3;
    (rod.position - cap.position).norm() - reference_stroke
}

impl Builder<'_> {
    fn limit_switches(&mut self) {
        let d = self.d;
        for (i, l) in d.limit_switches.iter().enumerate() {
            let location = format!("limit_switches[{i}] ({})", l.id);
            let Some(c) = d.cylinders.iter().find(|c| c.id == l.cylinder) else {
                self.faults.push(
                    location,
                    format!("cylinder refers to cylinder \"{}\", which does not exist", l.cylinder),
                );
                continue;
            };
            let enable = match &l.enable {
                Some(id) => match self.input(&location, "enable", id) {
                    Some(s) => Some(s),
                    None => continue,
                },
                None => None,
            };
            let cap = self.node(&location, "cylinder cap_node", &c.cap_node);
            let rod = self.node(&location, "cylinder rod_node", &c.rod_node);
            let (Some(cap), Some(rod)) = (cap, rod) else { continue };
            let window = SwitchWindow {
                on_above: l.on_above_mm.map(|x| x * 1e-3),
                on_below: l.on_below_mm.map(|x| x * 1e-3),
                width: l.width_mm * 1e-3,
            };
            let length0 = length_at_zero_stroke(c, &cap, &rod);
            let state = self
                .model
                .unknowns
                .add(format!("{}.s", l.id), Order::Algebraic, Field::Spool, 1.0);
            let e0 = enable.map_or(1.0, |s| self.model.signals.value(s, 0.0).clamp(0.0, 1.0));
            let s0 = e0 * window.value((rod.position - cap.position).norm() - length0).0;
            let switch = LimitSwitch::new(
                l.id.clone(),
                cap.dofs.translation,
                rod.dofs.translation,
                cap.position.into(),
                rod.position.into(),
                length0,
                state,
                window,
                enable,
            )
            .map(|x| Box::new(x) as Box<dyn Element>)
            .map_err(|e| e.to_string());
            if self.add(&location, switch).is_some() {
                self.set_initial(state, s0);
                self.switches.insert(l.id.clone(), state);
            }
        }
    }
}
