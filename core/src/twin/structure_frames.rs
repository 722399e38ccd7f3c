//! The deformed structure over a run, for drawing: node positions per
//! output time and the segments (beams, rods, cylinders, springs, hinges)
//! that join them.

use std::collections::HashMap;

use crate::machine::Machine;
use crate::machine::structure::StructuralElementSpec;
use crate::solve::State;

/// What a segment is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentKind {
    /// A beam (plain or with offset ends).
    Beam,
    /// A rod (length-controlled or passive).
    Rod,
    /// A hydraulic cylinder.
    Cylinder,
    /// A translational spring (e.g. a bearing).
    Spring,
    /// A hinge joint.
    Hinge,
}

/// One element drawn as a line between two nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Element id.
    pub element: String,
    /// Indices into [`StructureFrames::node_names`].
    pub nodes: [usize; 2],
    /// What it is.
    pub kind: SegmentKind,
}

/// Node positions over a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StructureFrames {
    /// Structural node ids, in machine order.
    pub node_names: Vec<String>,
    /// Elements between two nodes.
    pub segments: Vec<Segment>,
    /// Current node positions, m: one list (in node order) per output time.
    pub positions_m: Vec<Vec<[f64; 3]>>,
}

impl StructureFrames {
    /// Nodes and segments of the machine, no frames yet.
    pub fn new(machine: &Machine) -> Self {
        let node_names: Vec<String> = machine.structural_nodes.iter().map(|n| n.id.clone()).collect();
        let index: HashMap<&str, usize> = node_names.iter().enumerate().map(|(i, n)| (n.as_str(), i)).collect();
        let pair = |a: &str, b: &str| Some([*index.get(a)?, *index.get(b)?]);
        let mut segments = Vec::new();
        let d = &machine.description;
        for e in &d.structure.elements {
            let (nodes, kind) = match e {
                StructuralElementSpec::Beam { nodes, .. } | StructuralElementSpec::OffsetBeam { nodes, .. } => {
                    (nodes, SegmentKind::Beam)
                }
                StructuralElementSpec::Rod { nodes, .. } => (nodes, SegmentKind::Rod),
                StructuralElementSpec::Spring { nodes, .. } => (nodes, SegmentKind::Spring),
                StructuralElementSpec::Hinge { nodes, .. } => (nodes, SegmentKind::Hinge),
                StructuralElementSpec::Mass { .. } | StructuralElementSpec::Load { .. } => continue,
            };
            if let Some(nodes) = pair(&nodes[0], &nodes[1]) {
                segments.push(Segment {
                    element: e.id().to_string(),
                    nodes,
                    kind,
                });
            }
        }
        for c in &d.cylinders {
            if let Some(nodes) = pair(&c.cap_node, &c.rod_node) {
                segments.push(Segment {
                    element: c.id.clone(),
                    nodes,
                    kind: SegmentKind::Cylinder,
                });
            }
        }
        Self {
            node_names,
            segments,
            positions_m: Vec::new(),
        }
    }

    /// Appends the node positions (reference position plus displacement) at `state`.
    pub fn push(&mut self, machine: &Machine, state: &State) {
        let frame = machine
            .structural_nodes
            .iter()
            .map(|n| {
                let t = n.dofs.translation;
                [
                    n.position.x + state.u[t[0].0],
                    n.position.y + state.u[t[1].0],
                    n.position.z + state.u[t[2].0],
                ]
            })
            .collect();
        self.positions_m.push(frame);
    }
}
