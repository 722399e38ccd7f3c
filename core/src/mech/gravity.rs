//! Gravity as an element: the weight `m g s(t)` of mass points, applied as an
//! external load (residual `-m g s(t)`). A point may sit at an offset `z`
//! from its node, fixed in the node triad (offset beams, eccentric masses);
//! its weight then also loads the node's rotation through the rotating
//! lever `R z` (seed 000 eq. 43, 46), with the matching geometric stiffness.
//! The optional signal `s(t)` scales gravity (load stepping in statics).

use nalgebra::Vector3;

use super::error::{MechError, finite_vector, non_negative};
use super::rotated::{rotated_hessian, rotated_jacobian};
use crate::math::so3::{exp, tangent};
use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, SignalId, UnknownId};

/// A mass point loaded by gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityPoint {
    /// Translation unknowns of the node carrying the point.
    pub translation: [UnknownId; 3],
    /// Rotation unknowns of that node, needed when `offset` is not zero.
    pub rotation: Option<[UnknownId; 3]>,
    /// Offset of the point from the node in the node triad (= global axes in the reference state), m.
    pub offset: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
}

impl GravityPoint {
    /// A mass at a node.
    pub fn at_node(translation: [UnknownId; 3], mass: f64) -> Self {
        Self {
            translation,
            rotation: None,
            offset: Vector3::zeros(),
            mass,
        }
    }
}

#[derive(Clone, Debug)]
struct LocalPoint {
    t: [usize; 3],
    r: Option<[usize; 3]>,
    offset: Vector3<f64>,
    mass: f64,
}

/// Gravity acting on a set of mass points.
#[derive(Clone, Debug)]
pub struct Gravity {
    name: String,
    ids: Vec<UnknownId>,
    points: Vec<LocalPoint>,
    g: Vector3<f64>,
    scale: Option<SignalId>,
}

impl Gravity {
    /// Gravity `g` (m/s^2, e.g. `(0, 0, -9.81)`) on `points`, scaled by the
    /// signal `scale` when given.
    pub fn new(
        name: impl Into<String>,
        g: Vector3<f64>,
        scale: Option<SignalId>,
        points: &[GravityPoint],
    ) -> Result<Self, MechError> {
        let name = name.into();
        finite_vector(&name, "g", &g)?;
        let mut ids: Vec<UnknownId> = Vec::new();
        let local = |id: UnknownId, ids: &mut Vec<UnknownId>| match ids.iter().position(|x| *x == id) {
            Some(k) => k,
            None => {
                ids.push(id);
                ids.len() - 1
            }
        };
        let mut pts = Vec::with_capacity(points.len());
        for p in points {
            non_negative(&name, "mass", p.mass)?;
            finite_vector(&name, "offset", &p.offset)?;
            let t = p.translation.map(|id| local(id, &mut ids));
            let r = match p.rotation {
                Some(rot) if p.offset.norm() > 0.0 => Some(rot.map(|id| local(id, &mut ids))),
                None if p.offset.norm() > 0.0 => {
                    return Err(MechError::InvalidParameter {
                        element: name,
                        field: "offset",
                        value: p.offset.norm(),
                        reason: "an offset mass point needs the rotation unknowns of its node",
                    });
                }
                _ => None,
            };
            pts.push(LocalPoint {
                t,
                r,
                offset: p.offset,
                mass: p.mass,
            });
        }
        Ok(Self {
            name,
            ids,
            points: pts,
            g,
            scale,
        })
    }

    /// Total mass of the points, kg.
    pub fn total_mass(&self) -> f64 {
        self.points.iter().map(|p| p.mass).sum()
    }
}

impl Element for Gravity {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, ctx: &EvalContext, state: &LocalState, out: &mut LocalContribution) {
        let s = self.scale.map_or(1.0, |id| ctx.signals.value(id, ctx.t));
        for p in &self.points {
            let f = self.g * (p.mass * s);
            for k in 0..3 {
                out.residual[p.t[k]] -= f[k];
            }
            if let Some(r) = p.r {
                let psi = Vector3::new(state.u[r[0]], state.u[r[1]], state.u[r[2]]);
                let rot = exp(&psi);
                let t = tangent(&psi);
                let load = rotated_jacobian(&rot, &t, &p.offset).transpose() * f;
                let kk = rotated_hessian(&psi, &rot, &t, &p.offset, &f);
                for i in 0..3 {
                    out.residual[r[i]] -= load[i];
                    for j in 0..3 {
                        out.k[(r[i], r[j])] -= kk[(i, j)];
                    }
                }
            }
        }
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![EnergyTerm::PotentialEnergy.spec()]
    }

    /// Potential energy `-sum m s(t) g.(u + R z - z)` of the points relative
    /// to the reference geometry, J (a changing scale `s(t)` does work of its
    /// own that no element reports).
    fn outputs(&self, ctx: &EvalContext, state: &LocalState, out: &mut [f64]) {
        let s = self.scale.map_or(1.0, |id| ctx.signals.value(id, ctx.t));
        let mut energy = 0.0;
        for p in &self.points {
            let mut d = Vector3::new(state.u[p.t[0]], state.u[p.t[1]], state.u[p.t[2]]);
            if let Some(r) = p.r {
                let psi = Vector3::new(state.u[r[0]], state.u[r[1]], state.u[r[2]]);
                d += exp(&psi) * p.offset - p.offset;
            }
            energy -= p.mass * s * self.g.dot(&d);
        }
        out[0] = energy;
    }
}
