//! Point mass with rotary inertia at a node (seed 000 ch. 3.1.1, the
//! cassette): translational inertia `m u''` and the rotary inertia of a rigid
//! triad with tensor `J` fixed in the node triad (see [`super::inertia`]:
//! exact gyroscopic and centrifugal tangents).

use nalgebra::{Matrix3, Vector3};

use super::error::{MechError, non_negative};
use super::gravity::GravityPoint;
use super::inertia::rotary_inertia;
use super::node::NodeDofs;
use crate::math::so3::tangent;
use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, UnknownId};

/// A rigid body lumped at a node.
#[derive(Clone, Debug)]
pub struct PointMass {
    name: String,
    ids: Vec<UnknownId>,
    node: NodeDofs,
    mass: f64,
    inertia: Matrix3<f64>,
}

impl PointMass {
    /// Mass `mass` (kg) and inertia tensor `inertia` (kg m^2, about the node,
    /// in the node triad = global axes in the reference state; symmetric,
    /// positive semi-definite).
    pub fn new(name: impl Into<String>, node: NodeDofs, mass: f64, inertia: Matrix3<f64>) -> Result<Self, MechError> {
        let name = name.into();
        non_negative(&name, "mass", mass)?;
        let asym = (inertia - inertia.transpose()).abs().max();
        let scale = inertia.abs().max();
        if !scale.is_finite() || asym > 1e-12 * scale {
            return Err(MechError::InvalidParameter {
                element: name,
                field: "inertia",
                value: asym,
                reason: "the inertia tensor must be finite and symmetric",
            });
        }
        let eig = inertia.symmetric_eigenvalues();
        if eig.iter().any(|&l| l < -1e-12 * scale) {
            return Err(MechError::InvalidParameter {
                element: name,
                field: "inertia",
                value: eig.min(),
                reason: "the inertia tensor must be positive semi-definite",
            });
        }
        Ok(Self {
            name,
            ids: node.ids().to_vec(),
            node,
            mass,
            inertia,
        })
    }

    /// Kinetic energy `m v.v / 2 + W.J W / 2` with the material angular
    /// velocity `W = T(psi) psi'`, J (local state order of [`Element::unknowns`]).
    pub fn kinetic_energy(&self, u: &[f64], v: &[f64]) -> f64 {
        let v3 = |x: &[f64], at: usize| Vector3::new(x[at], x[at + 1], x[at + 2]);
        let w = tangent(&v3(u, 3)) * v3(v, 3);
        let vt = v3(v, 0);
        0.5 * self.mass * vt.dot(&vt) + 0.5 * w.dot(&(self.inertia * w))
    }

    /// The gravity point of this mass.
    pub fn gravity_point(&self) -> GravityPoint {
        GravityPoint::at_node(self.node.translation, self.mass)
    }
}

impl Element for PointMass {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        for i in 0..3 {
            out.residual[i] += self.mass * s.a[i];
            out.m[(i, i)] += self.mass;
        }
        let v3 = |x: &[f64]| Vector3::new(x[3], x[4], x[5]);
        let r = rotary_inertia(&self.inertia, &v3(s.u), &v3(s.v), &v3(s.a));
        for i in 0..3 {
            out.residual[3 + i] += r.force[i];
            for j in 0..3 {
                out.k[(3 + i, 3 + j)] += r.k[(i, j)];
                out.c[(3 + i, 3 + j)] += r.c[(i, j)];
                out.m[(3 + i, 3 + j)] += r.m[(i, j)];
            }
        }
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![EnergyTerm::KineticEnergy.spec()]
    }

    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        out[0] = self.kinetic_energy(s.u, s.v);
    }
}
