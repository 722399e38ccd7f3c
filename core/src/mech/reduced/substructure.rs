//! A beam substructure: nodes, Reissner beams between them and the interface
//! nodes through which it attaches to the rest of the machine; its linear
//! stiffness and mass on the undeformed configuration (seed 001 eq. 2.2).
//!
//! The linear matrices are the tangents of the existing [`ReissnerBeam`]
//! at the reference state: there the stress resultants vanish, so the
//! geometric stiffness is zero and the tangent is the linear beam stiffness;
//! the mass is the beam's (consistent translational, lumped rotary) mass.
//! The six unknowns of substructure node `k` are `6k .. 6k + 6`
//! (`ux, uy, uz, rx, ry, rz`, small rotations about the global axes).

use nalgebra::{DMatrix, Vector3};

use super::error::ReducedError;
use crate::mech::{BeamOrientation, NodeDofs, ReissnerBeam, SectionProperties};
use crate::model::{Element, EvalContext, LocalContribution, LocalState, Signals, UnknownId};

/// One beam of a substructure.
#[derive(Clone, Debug, PartialEq)]
pub struct SubstructureBeam {
    /// Beam name (unique in the substructure), used in stress outputs.
    pub name: String,
    /// Indices of its two nodes in [`Substructure::positions`].
    pub nodes: [usize; 2],
    /// Section axes.
    pub orientation: BeamOrientation,
    /// Section constants.
    pub section: SectionProperties,
}

/// A beam model of one flexible body in its undeformed configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Substructure {
    /// Body name for messages.
    pub name: String,
    /// Reference positions of the nodes, m.
    pub positions: Vec<Vector3<f64>>,
    /// The beams.
    pub beams: Vec<SubstructureBeam>,
    /// Indices of the interface nodes; the first one carries the body frame.
    pub interface: Vec<usize>,
}

/// The substructure's beams built as [`ReissnerBeam`] elements on local unknowns `6k ..`.
#[derive(Clone, Debug)]
pub(crate) struct BuiltBeams {
    pub(crate) beams: Vec<ReissnerBeam>,
}

/// The unknowns `6k .. 6k + 6` of substructure node `k`.
pub(crate) fn local_node(k: usize) -> NodeDofs {
    let i = 6 * k;
    NodeDofs {
        translation: [UnknownId(i), UnknownId(i + 1), UnknownId(i + 2)],
        rotation: [UnknownId(i + 3), UnknownId(i + 4), UnknownId(i + 5)],
    }
}

impl Substructure {
    /// Number of nodal unknowns, `6 * nodes`.
    pub fn dofs(&self) -> usize {
        6 * self.positions.len()
    }

    /// Checks node indices, names and the interface list; builds the beams.
    pub(crate) fn build(&self) -> Result<BuiltBeams, ReducedError> {
        let invalid = |reason: String| ReducedError::Invalid {
            body: self.name.clone(),
            reason,
        };
        let n = self.positions.len();
        if let Some(k) = self.positions.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
            return Err(invalid(format!("node {k} has a non-finite position")));
        }
        if self.beams.is_empty() {
            return Err(invalid("the substructure has no beams".into()));
        }
        if self.interface.is_empty() {
            return Err(invalid("the substructure needs at least one interface node".into()));
        }
        for (k, &i) in self.interface.iter().enumerate() {
            if i >= n {
                return Err(invalid(format!("interface node {i} does not exist ({n} nodes)")));
            }
            if self.interface[..k].contains(&i) {
                return Err(invalid(format!("interface node {i} is listed twice")));
            }
        }
        let mut used = vec![false; n];
        let mut beams = Vec::with_capacity(self.beams.len());
        for (k, b) in self.beams.iter().enumerate() {
            if self.beams[..k].iter().any(|o| o.name == b.name) {
                return Err(invalid(format!("two beams are named {}", b.name)));
            }
            let [i, j] = b.nodes;
            if i >= n || j >= n {
                return Err(invalid(format!(
                    "beam {} refers to node {}, which does not exist ({n} nodes)",
                    b.name,
                    i.max(j)
                )));
            }
            used[i] = true;
            used[j] = true;
            let beam = ReissnerBeam::new(
                b.name.clone(),
                [local_node(i), local_node(j)],
                [self.positions[i], self.positions[j]],
                b.orientation,
                b.section,
            )
            .map_err(|source| ReducedError::Beam {
                body: self.name.clone(),
                source,
            })?;
            beams.push(beam);
        }
        if let Some(k) = used.iter().position(|u| !u) {
            return Err(invalid(format!("node {k} belongs to no beam")));
        }
        Ok(BuiltBeams { beams })
    }

    /// Linear stiffness and mass over all `6 * nodes` unknowns (seed 001 eq. 2.2).
    pub fn linear_matrices(&self) -> Result<(DMatrix<f64>, DMatrix<f64>), ReducedError> {
        Ok(self.build()?.linear_matrices(self.dofs()))
    }
}

impl BuiltBeams {
    /// Assembles the beams' tangents at the reference state.
    pub(crate) fn linear_matrices(&self, dofs: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut k = DMatrix::zeros(dofs, dofs);
        let mut m = DMatrix::zeros(dofs, dofs);
        let signals = Signals::new();
        let ctx = EvalContext {
            t: 0.0,
            signals: &signals,
        };
        let z = [0.0; 12];
        for beam in &self.beams {
            let mut out = LocalContribution::new(12);
            beam.evaluate(&ctx, &LocalState { u: &z, v: &z, a: &z }, &mut out);
            let ids = beam.unknowns();
            for (a, ia) in ids.iter().enumerate() {
                for (b, ib) in ids.iter().enumerate() {
                    k[(ia.0, ib.0)] += out.k[(a, b)];
                    m[(ia.0, ib.0)] += out.m[(a, b)];
                }
            }
        }
        (k, m)
    }
}
