//! Length-controlled rod (seed 000 ch. 2.3.3, eq. 47-54) with Green strain
//! measured from an unstressed length that follows an input signal.
//!
//! With `d = x2 - x1`, current length `l = |d|` and unstressed length
//! `Lu(t) = L0 + s(t)` (`L0` from the reference positions, `s` the signal,
//! zero when none is given), the Green strain is `e = (l^2 - Lu^2) / (2 Lu^2)`
//! (eq. 49) and the strain energy `EA Lu e^2 / 2`:
//!
//! - internal force on node 2 `f = EA e / Lu d`, node 1 `-f` (eq. 51);
//! - stiffness block `EA / Lu (e I + d d^T / Lu^2)`, `[K, -K; -K, K]` (eq. 52: material + geometric);
//! - consistent mass `m / 6 [2 I, I; I, 2 I]`, `m` the rod's mass (eq. 53-54).
//!
//! `Lu` is a function of time only, so `K` is exact (eq. 52's neglected time
//! derivative is not a derivative with respect to an unknown). The axial
//! force reported is the true force `EA e l / Lu` (second Piola-Kirchhoff
//! stress times the stretch). `Lu` is kept above `1e-6 L0`.

use nalgebra::Vector3;

use super::error::{MechError, finite_vector, non_negative, positive};
use super::gravity::GravityPoint;
use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, SignalId, UnknownId};

/// A two-node rod with controlled unstressed length.
#[derive(Clone, Debug)]
pub struct LengthControlledRod {
    name: String,
    ids: Vec<UnknownId>,
    x1: Vector3<f64>,
    x2: Vector3<f64>,
    length: f64,
    ea: f64,
    mass: f64,
    extension: Option<SignalId>,
}

impl LengthControlledRod {
    /// A rod between translation triples `nodes` at reference `positions`,
    /// axial stiffness `ea` (N), total mass `mass` (kg), unstressed length
    /// `L0 + extension(t)` (m) when a signal is given, else `L0`.
    pub fn new(
        name: impl Into<String>,
        nodes: [[UnknownId; 3]; 2],
        positions: [Vector3<f64>; 2],
        ea: f64,
        mass: f64,
        extension: Option<SignalId>,
    ) -> Result<Self, MechError> {
        let name = name.into();
        finite_vector(&name, "node 1 position", &positions[0])?;
        finite_vector(&name, "node 2 position", &positions[1])?;
        positive(&name, "EA", ea)?;
        non_negative(&name, "mass", mass)?;
        let length = (positions[1] - positions[0]).norm();
        if length.is_nan() || length <= 0.0 {
            return Err(MechError::ZeroLength { element: name, length });
        }
        let mut ids = nodes[0].to_vec();
        ids.extend(nodes[1]);
        Ok(Self {
            name,
            ids,
            x1: positions[0],
            x2: positions[1],
            length,
            ea,
            mass,
            extension,
        })
    }

    /// Reference length `L0`, m.
    pub fn reference_length(&self) -> f64 {
        self.length
    }

    /// Gravity points: half the mass at each node.
    pub fn gravity_points(&self) -> [GravityPoint; 2] {
        let t = |k: usize| [self.ids[3 * k], self.ids[3 * k + 1], self.ids[3 * k + 2]];
        [
            GravityPoint::at_node(t(0), self.mass / 2.0),
            GravityPoint::at_node(t(1), self.mass / 2.0),
        ]
    }

    fn unstressed(&self, ctx: &EvalContext) -> f64 {
        let s = self.extension.map_or(0.0, |id| ctx.signals.value(id, ctx.t));
        (self.length + s).max(1e-6 * self.length)
    }

    fn chord(&self, u: &[f64]) -> Vector3<f64> {
        self.x2 - self.x1 + Vector3::new(u[3] - u[0], u[4] - u[1], u[5] - u[2])
    }
}

impl Element for LengthControlledRod {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, ctx: &EvalContext, state: &LocalState, out: &mut LocalContribution) {
        let lu = self.unstressed(ctx);
        let d = self.chord(state.u);
        let e = (d.norm_squared() - lu * lu) / (2.0 * lu * lu);
        let f = d * (self.ea * e / lu);
        let k = (nalgebra::Matrix3::identity() * e + d * d.transpose() / (lu * lu)) * (self.ea / lu);
        let mt = self.mass / 6.0;
        for i in 0..3 {
            out.residual[i] -= f[i];
            out.residual[3 + i] += f[i];
            for j in 0..3 {
                out.k[(i, j)] += k[(i, j)];
                out.k[(3 + i, 3 + j)] += k[(i, j)];
                out.k[(i, 3 + j)] -= k[(i, j)];
                out.k[(3 + i, j)] -= k[(i, j)];
            }
            out.m[(i, i)] += 2.0 * mt;
            out.m[(3 + i, 3 + i)] += 2.0 * mt;
            out.m[(i, 3 + i)] += mt;
            out.m[(3 + i, i)] += mt;
            out.residual[i] += mt * (2.0 * state.a[i] + state.a[3 + i]);
            out.residual[3 + i] += mt * (state.a[i] + 2.0 * state.a[3 + i]);
        }
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![
            OutputSpec::new("N", "N"),
            OutputSpec::new("length", "m"),
            OutputSpec::new("unstressed_length", "m"),
            EnergyTerm::StrainEnergy.spec(),
            EnergyTerm::KineticEnergy.spec(),
        ]
    }

    /// Axial force, length, unstressed length, the strain energy
    /// `EA Lu e^2 / 2` (J; a changing unstressed length does work of its own
    /// that no element reports) and the kinetic energy of the consistent
    /// mass `m (v1.v1 + v1.v2 + v2.v2) / 6` (J).
    fn outputs(&self, ctx: &EvalContext, state: &LocalState, out: &mut [f64]) {
        let lu = self.unstressed(ctx);
        let l = self.chord(state.u).norm();
        let e = (l * l - lu * lu) / (2.0 * lu * lu);
        out[0] = self.ea * e * l / lu;
        out[1] = l;
        out[2] = lu;
        out[3] = 0.5 * self.ea * lu * e * e;
        let v = state.v;
        let dot = |i: usize, j: usize| v[i] * v[j] + v[i + 1] * v[j + 1] + v[i + 2] * v[j + 2];
        out[4] = self.mass / 6.0 * (dot(0, 0) + dot(0, 3) + dot(3, 3));
    }
}
