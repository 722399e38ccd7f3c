//! The build context: the model under construction, the fault list, and the
//! resolvers that turn the ids of a description (structural nodes, pressure
//! nodes, inputs, sections, limit switches) into model unknowns and
//! signals. A resolver that cannot find an id records a fault naming the
//! field and returns `None`, so every missing reference of a spec is
//! reported before the spec gives up.

use std::collections::HashMap;

use super::super::description::MachineDescription;
use super::super::fault::Faults;
use super::options::BuildOptions;
use super::section::section_properties;
use super::{MachineCylinder, MachineInput, MachinePayload, PressureNode, StructuralNode};
use crate::hyd::{EndKind, Fluid};
use crate::mech::{GravityPoint, SectionProperties};
use crate::model::{Element, Model, SignalId, UnknownId};

/// A reference that did not resolve (its fault is already recorded).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(in crate::machine) struct MissingReference;

/// A pressure node as the resolvers know it.
#[derive(Clone, Copy, Debug)]
pub(super) struct ResolvedPressure {
    pub unknown: UnknownId,
    pub has_volume: bool,
    pub tank: bool,
}

/// Everything a spec's build function reads and writes.
pub(in crate::machine) struct BuildContext<'d> {
    /// The description being built.
    pub d: &'d MachineDescription,
    /// How to build it.
    pub options: BuildOptions,
    /// Every fault found so far.
    pub faults: Faults,
    /// The model under construction.
    pub model: Model,
    /// Initial values of the unknowns (zero where not set).
    pub initial_u: Vec<f64>,
    /// Mass points that gravity acts on, in the order elements report them.
    pub gravity_points: Vec<GravityPoint>,
    /// The circuit's fluid, once a stage that needs it has resolved it
    /// ([`BuildContext::resolve_fluid`]).
    pub fluid: Option<Fluid>,
    pub(super) machine_inputs: Vec<MachineInput>,
    pub(super) structural_nodes: Vec<StructuralNode>,
    pub(super) pressure_nodes: Vec<PressureNode>,
    pub(super) cylinders: Vec<MachineCylinder>,
    pub(super) payloads: Vec<MachinePayload>,
    inputs: HashMap<String, SignalId>,
    nodes: HashMap<String, usize>,
    pressure: HashMap<String, ResolvedPressure>,
    switches: HashMap<String, UnknownId>,
}

impl<'d> BuildContext<'d> {
    /// An empty model for `d`.
    pub(super) fn new(d: &'d MachineDescription, options: BuildOptions) -> Self {
        Self {
            d,
            options,
            faults: Faults::new(),
            model: Model::new(),
            initial_u: Vec::new(),
            gravity_points: Vec::new(),
            fluid: None,
            machine_inputs: Vec::new(),
            structural_nodes: Vec::new(),
            pressure_nodes: Vec::new(),
            cylinders: Vec::new(),
            payloads: Vec::new(),
            inputs: HashMap::new(),
            nodes: HashMap::new(),
            pressure: HashMap::new(),
            switches: HashMap::new(),
        }
    }

    // ------------------------------------------------------------ registering

    /// Registers an input's signal under its id.
    pub(super) fn register_input(&mut self, id: &str, signal: SignalId) {
        self.inputs.insert(id.to_string(), signal);
    }

    /// Registers a structural node.
    pub(super) fn register_node(&mut self, node: StructuralNode) {
        self.nodes.insert(node.id.clone(), self.structural_nodes.len());
        self.structural_nodes.push(node);
    }

    /// Registers a pressure node.
    pub(super) fn register_pressure(&mut self, id: &str, resolved: ResolvedPressure) {
        self.pressure.insert(id.to_string(), resolved);
        self.pressure_nodes.push(PressureNode {
            id: id.to_string(),
            unknown: resolved.unknown,
            tank: resolved.tank,
        });
    }

    /// Registers a limit switch's state.
    pub(super) fn register_switch(&mut self, id: &str, state: UnknownId) {
        self.switches.insert(id.to_string(), state);
    }

    // ------------------------------------------------------------- resolvers

    /// The signal of input `id` (`field` names where the reference is).
    pub fn input(&mut self, location: &str, field: &str, id: &str) -> Option<SignalId> {
        let found = self.inputs.get(id).copied();
        if found.is_none() {
            self.faults.push(
                location,
                format!("{field} refers to input \"{id}\", which does not exist"),
            );
        }
        found
    }

    /// An optional input reference: `Ok(None)` when absent, an error when
    /// given but missing (the fault is recorded).
    pub fn optional_input(
        &mut self,
        location: &str,
        field: &str,
        id: Option<&str>,
    ) -> Result<Option<SignalId>, MissingReference> {
        match id {
            Some(id) => self.input(location, field, id).map(Some).ok_or(MissingReference),
            None => Ok(None),
        }
    }

    /// The machine input of that id (built inputs only).
    pub(super) fn machine_input(&self, id: &str) -> Option<&MachineInput> {
        self.machine_inputs.iter().find(|i| i.id == id)
    }

    /// The structural node `id`.
    pub fn node(&mut self, location: &str, field: &str, id: &str) -> Option<StructuralNode> {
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
    pub fn node_pair(
        &mut self,
        location: &str,
        nodes: &[String; 2],
    ) -> (Option<StructuralNode>, Option<StructuralNode>) {
        (
            self.node(location, "nodes[0]", &nodes[0]),
            self.node(location, "nodes[1]", &nodes[1]),
        )
    }

    /// The structural node whose first translation is `first`.
    pub(super) fn node_with_translation(&self, first: UnknownId) -> Option<&StructuralNode> {
        self.structural_nodes.iter().find(|n| n.dofs.translation[0] == first)
    }

    /// The properties of section `id`.
    pub fn section(&mut self, location: &str, id: &str) -> Option<SectionProperties> {
        let s = &self.d.structure;
        let Some(spec) = s.sections.iter().find(|x| x.id == id) else {
            self.faults.push(
                location,
                format!("section refers to section \"{id}\", which does not exist"),
            );
            return None;
        };
        section_properties(spec, &s.materials, &mut self.faults)
    }

    /// The pressure unknown of hydraulic node `id` and how a line end sees it
    /// (a node with volume or a tank takes a pressure, a junction a flow).
    pub fn pressure(&mut self, location: &str, field: &str, id: &str) -> Option<(UnknownId, EndKind)> {
        match self.pressure.get(id) {
            Some(r) => Some((
                r.unknown,
                if r.has_volume || r.tank {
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

    /// The state unknown of limit switch `id`.
    pub fn switch(&mut self, location: &str, id: &str) -> Option<UnknownId> {
        let found = self.switches.get(id).copied();
        if found.is_none() {
            self.faults.push(
                location,
                format!("switch refers to limit switch \"{id}\", which does not exist"),
            );
        }
        found
    }

    /// Resolves the fluid of the circuit into [`BuildContext::fluid`]
    /// (a fault if it is missing or invalid); returns whether there is one.
    pub fn resolve_fluid(&mut self) -> bool {
        self.fluid = match &self.d.fluid {
            None => {
                self.faults
                    .push("fluid", "the machine has a hydraulic circuit but no fluid is given");
                None
            }
            Some(f) => match super::fluid::fluid(f) {
                Ok(fl) => Some(fl),
                Err(e) => {
                    self.faults.push("fluid", e.to_string());
                    None
                }
            },
        };
        self.fluid.is_some()
    }

    // ------------------------------------------------------------ the model

    /// Adds an element; a failed construction or a rejected element becomes
    /// a fault at `location`. Returns the element's model index.
    pub fn add<E: ToString>(&mut self, location: &str, element: Result<Box<dyn Element>, E>) -> Option<usize> {
        match element {
            Ok(e) => match self.model.add_element(e) {
                Ok(i) => Some(i),
                Err(err) => {
                    self.faults.push(location, err.to_string());
                    None
                }
            },
            Err(message) => {
                self.faults.push(location, message.to_string());
                None
            }
        }
    }

    /// Sets the initial value of an unknown.
    pub fn set_initial(&mut self, id: UnknownId, value: f64) {
        if self.initial_u.len() <= id.0 {
            self.initial_u.resize(id.0 + 1, 0.0);
        }
        self.initial_u[id.0] = value;
    }

    /// The initial value of an unknown set so far (zero if none).
    pub fn initial(&self, id: UnknownId) -> f64 {
        self.initial_u.get(id.0).copied().unwrap_or(0.0)
    }
}

/// Boxes a built element for [`BuildContext::add`].
pub(in crate::machine) fn boxed<T: Element + 'static, E>(r: Result<T, E>) -> Result<Box<dyn Element>, E> {
    r.map(|x| Box::new(x) as Box<dyn Element>)
}
