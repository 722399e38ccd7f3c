//! Zero-length translational spring-damper between two nodes (seed 000
//! ch. 2.3.4, eq. 55-57): strain energy `(u2 - u1)^T K (u2 - u1) / 2` with a
//! diagonal stiffness `K = diag(kx, ky, kz)` in global axes, plus an
//! optional viscous damping `diag(cx, cy, cz)` on the relative velocity.

use nalgebra::Vector3;

use super::error::MechError;
use super::error::non_negative;
use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, UnknownId};

/// A linear spring (and damper) on the relative displacement of two nodes.
#[derive(Clone, Debug)]
pub struct TranslationalSpring {
    name: String,
    ids: Vec<UnknownId>,
    stiffness: Vector3<f64>,
    damping: Vector3<f64>,
}

impl TranslationalSpring {
    /// Stiffness (N/m) and damping (N s/m) per global axis between translation triples `nodes`.
    pub fn new(
        name: impl Into<String>,
        nodes: [[UnknownId; 3]; 2],
        stiffness: Vector3<f64>,
        damping: Vector3<f64>,
    ) -> Result<Self, MechError> {
        let name = name.into();
        for k in 0..3 {
            non_negative(&name, "stiffness", stiffness[k])?;
            non_negative(&name, "damping", damping[k])?;
        }
        let mut ids = nodes[0].to_vec();
        ids.extend(nodes[1]);
        Ok(Self {
            name,
            ids,
            stiffness,
            damping,
        })
    }

    /// An isotropic spring `k` (N/m) without damping.
    pub fn isotropic(name: impl Into<String>, nodes: [[UnknownId; 3]; 2], k: f64) -> Result<Self, MechError> {
        Self::new(name, nodes, Vector3::repeat(k), Vector3::zeros())
    }
}

impl Element for TranslationalSpring {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        for i in 0..3 {
            let f = self.stiffness[i] * (s.u[3 + i] - s.u[i]) + self.damping[i] * (s.v[3 + i] - s.v[i]);
            out.residual[i] -= f;
            out.residual[3 + i] += f;
            for (mat, c) in [(&mut out.k, self.stiffness[i]), (&mut out.c, self.damping[i])] {
                mat[(i, i)] += c;
                mat[(3 + i, 3 + i)] += c;
                mat[(i, 3 + i)] -= c;
                mat[(3 + i, i)] -= c;
            }
        }
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![
            OutputSpec::new("Fx", "N"),
            OutputSpec::new("Fy", "N"),
            OutputSpec::new("Fz", "N"),
            EnergyTerm::StrainEnergy.spec(),
            EnergyTerm::PowerLoss.spec(),
        ]
    }

    /// Force components, the spring energy `sum k_i d_i^2 / 2` (J) and the
    /// damper's dissipation `sum c_i (d_i')^2` (W).
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let (mut energy, mut loss) = (0.0, 0.0);
        for i in 0..3 {
            let (d, dv) = (s.u[3 + i] - s.u[i], s.v[3 + i] - s.v[i]);
            out[i] = self.stiffness[i] * d + self.damping[i] * dv;
            energy += 0.5 * self.stiffness[i] * d * d;
            loss += self.damping[i] * dv * dv;
        }
        out[3] = energy;
        out[4] = loss;
    }
}
