//! Check valve: opens for flow from node 1 to node 2 once `p1 - p2` exceeds
//! the cracking pressure, fully open `dp_open` above it, C1 throughout:
//! `A = A_leak + A_max r((dp - p_crack) / dp_open)` with the rounded ramp `r`,
//! flow by the Ellman-Piché law. Unknowns `[p1, p2]`.

use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, UnknownId};

use super::error::{HydError, non_negative, positive};
use super::orifice::OrificeLaw;
use super::smooth::rounded_ramp;

/// Parameters of a check valve (also the check part of a load holding valve).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckValveParams {
    /// Cracking pressure, Pa.
    pub crack_pressure: f64,
    /// Pressure rise from cracking to full opening, Pa.
    pub open_band: f64,
    /// Full opening area, m^2.
    pub max_area: f64,
    /// Leakage area, m^2.
    pub leakage: f64,
    /// Flow law.
    pub law: OrificeLaw,
}

impl CheckValveParams {
    /// Validates; `c` names the owner.
    pub fn validate(&self, c: &str) -> Result<(), HydError> {
        non_negative(c, "crack_pressure", self.crack_pressure)?;
        positive(c, "open_band", self.open_band)?;
        positive(c, "max_area", self.max_area)?;
        non_negative(c, "leakage", self.leakage)?;
        Ok(())
    }

    /// Flow in the free direction for pressure difference `dp` and `dQ/ddp`.
    pub fn flow(&self, dp: f64) -> (f64, f64) {
        let (r, dr) = rounded_ramp((dp - self.crack_pressure) / self.open_band, 0.5);
        let a = self.leakage + self.max_area * r;
        let (q, dq, dqa) = self.law.flow(dp, a);
        (q, dq + dqa * self.max_area * dr / self.open_band)
    }
}

/// A check valve element, free flow 1 -> 2.
#[derive(Clone, Debug)]
pub struct CheckValve {
    name: String,
    ids: [UnknownId; 2],
    p: CheckValveParams,
}

impl CheckValve {
    /// A check valve between `p1` and `p2`.
    pub fn new(name: impl Into<String>, p1: UnknownId, p2: UnknownId, p: CheckValveParams) -> Result<Self, HydError> {
        let name = name.into();
        p.validate(&format!("check valve {name}"))?;
        Ok(Self { name, ids: [p1, p2], p })
    }
}

impl Element for CheckValve {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let (q, dq) = self.p.flow(s.u[0] - s.u[1]);
        out.residual[0] += q;
        out.residual[1] -= q;
        out.k[(0, 0)] += dq;
        out.k[(0, 1)] -= dq;
        out.k[(1, 0)] -= dq;
        out.k[(1, 1)] += dq;
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("flow", "m3/s"), EnergyTerm::PowerLoss.spec()]
    }
    /// Flow, and the power dissipated `(p1 - p2) Q`.
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let q = self.p.flow(s.u[0] - s.u[1]).0;
        out[0] = q;
        out[1] = (s.u[0] - s.u[1]) * q;
    }
}
