//! Constant-flow pump (seed 000 ch. 2.5.5 and ch. 4: a fixed displacement
//! pump at constant speed) with optional leakage and pressure limit.
//!
//! Flow from the inlet node to the outlet node:
//! `Q = Q_n(t) (1 - r((p_out - p_limit) / dp_band)) - k_leak (p_out - p_in)`,
//! where `r` is the C1 rounded ramp: above the limit the delivered flow falls
//! to zero over `dp_band` (a pressure-compensated pump). The tank is a node
//! held by `Model::prescribe` at its constant pressure.

use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, SignalId, UnknownId};

use super::error::{HydError, non_negative, positive};
use super::smooth::rounded_ramp;

/// Where the pump's nominal flow comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PumpFlow {
    /// Constant, m^3/s.
    Constant(f64),
    /// A signal, m^3/s.
    Signal(SignalId),
}

/// Pressure limit of a compensated pump.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureLimit {
    /// Outlet pressure where the flow starts to fall, Pa.
    pub pressure: f64,
    /// Pressure band over which it falls to zero, Pa.
    pub band: f64,
}

/// A pump from `inlet` to `outlet`; unknowns `[p_in, p_out]`.
#[derive(Clone, Debug)]
pub struct Pump {
    name: String,
    ids: [UnknownId; 2],
    flow: PumpFlow,
    leakage: f64,
    limit: Option<PressureLimit>,
}

impl Pump {
    /// A pump with nominal flow `flow`, leakage coefficient `leakage`
    /// (m^3/(s Pa), 0 for none) and an optional pressure limit.
    pub fn new(
        name: impl Into<String>,
        inlet: UnknownId,
        outlet: UnknownId,
        flow: PumpFlow,
        leakage: f64,
        limit: Option<PressureLimit>,
    ) -> Result<Self, HydError> {
        let name = name.into();
        let c = format!("pump {name}");
        if let PumpFlow::Constant(q) = flow {
            non_negative(&c, "flow", q)?;
        }
        non_negative(&c, "leakage", leakage)?;
        if let Some(l) = limit {
            positive(&c, "limit.pressure", l.pressure)?;
            positive(&c, "limit.band", l.band)?;
        }
        Ok(Self {
            name,
            ids: [inlet, outlet],
            flow,
            leakage,
            limit,
        })
    }

    /// Delivered flow and its derivatives with respect to `p_in`, `p_out`.
    fn delivered(&self, ctx: &EvalContext, s: &LocalState) -> (f64, f64, f64) {
        let qn = match self.flow {
            PumpFlow::Constant(q) => q,
            PumpFlow::Signal(id) => ctx.signals.value(id, ctx.t),
        };
        let (p_in, p_out) = (s.u[0], s.u[1]);
        let (mut q, mut dq_out) = (qn, 0.0);
        if let Some(l) = self.limit {
            let (r, dr) = rounded_ramp((p_out - l.pressure) / l.band, 0.5);
            q = qn * (1.0 - r);
            dq_out = -qn * dr / l.band;
        }
        q -= self.leakage * (p_out - p_in);
        (q, self.leakage, dq_out - self.leakage)
    }
}

impl Element for Pump {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let (q, dq_in, dq_out) = self.delivered(ctx, s);
        // inlet loses q, outlet gains q
        out.residual[0] += q;
        out.residual[1] -= q;
        out.k[(0, 0)] += dq_in;
        out.k[(0, 1)] += dq_out;
        out.k[(1, 0)] -= dq_in;
        out.k[(1, 1)] -= dq_out;
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("flow", "m3/s"), EnergyTerm::SuppliedPower.spec()]
    }
    /// Flow, and the hydraulic power delivered `(p_out - p_in) Q`.
    fn outputs(&self, ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let q = self.delivered(ctx, s).0;
        out[0] = q;
        out[1] = (s.u[1] - s.u[0]) * q;
    }
}
