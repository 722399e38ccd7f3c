//! Spool dynamics of a proportional or on/off valve (seed 003 "valve
//! dynamics"): the command passes a saturation, a transport delay and a
//! second-order response,
//!
//! `x'' + 2 zeta omega x' + omega^2 x = omega^2 sat(u(t - tau))`.
//!
//! Unknowns `[x, v]` (first order); rows `dx/dt - v` and
//! `(dv/dt + 2 zeta omega v) / omega^2 + x - sat(u(t - tau))` (the velocity row
//! divided by `omega^2` so both rows are in position units).

use crate::model::{Element, EvalContext, LocalContribution, LocalState, OutputSpec, SignalId, UnknownId};

use super::error::{HydError, non_negative, positive};

/// Parameters of the spool response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpoolResponse {
    /// Natural angular frequency, rad/s.
    pub omega: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// Transport delay, s.
    pub delay: f64,
    /// Saturation limits of the command (relative spool position).
    pub min: f64,
    /// Upper saturation limit.
    pub max: f64,
}

impl SpoolResponse {
    /// Checks the parameters; `component` names the owner.
    pub fn validate(&self, component: &str) -> Result<(), HydError> {
        positive(component, "spool.omega", self.omega)?;
        non_negative(component, "spool.zeta", self.zeta)?;
        non_negative(component, "spool.delay", self.delay)?;
        super::error::finite(component, "spool.min", self.min)?;
        super::error::finite(component, "spool.max", self.max)?;
        if self.max <= self.min {
            return Err(HydError::InvalidParameter {
                component: component.into(),
                field: "spool.max",
                value: self.max,
                reason: "must exceed spool.min",
            });
        }
        Ok(())
    }

    /// The saturated, delayed command at time `t`.
    pub fn command(&self, ctx: &EvalContext, signal: SignalId) -> f64 {
        ctx.signals.value(signal, ctx.t - self.delay).clamp(self.min, self.max)
    }

    /// Adds the two spool rows at local indices `ix` (position) and `iv` (velocity).
    /// The residual of [`Self::add_rows`] alone.
    pub fn add_residual_rows(&self, cmd: f64, ix: usize, iv: usize, s: &LocalState, out: &mut LocalContribution) {
        let (x, v) = (s.u[ix], s.u[iv]);
        out.residual[ix] += s.v[ix] - v;
        let w2 = self.omega * self.omega;
        out.residual[iv] += (s.v[iv] + 2.0 * self.zeta * self.omega * v) / w2 + x - cmd;
    }

    pub fn add_rows(&self, cmd: f64, ix: usize, iv: usize, s: &LocalState, out: &mut LocalContribution) {
        let (x, v) = (s.u[ix], s.u[iv]);
        out.residual[ix] += s.v[ix] - v;
        out.c[(ix, ix)] += 1.0;
        out.k[(ix, iv)] -= 1.0;
        let w2 = self.omega * self.omega;
        out.residual[iv] += (s.v[iv] + 2.0 * self.zeta * self.omega * v) / w2 + x - cmd;
        out.c[(iv, iv)] += 1.0 / w2;
        out.k[(iv, iv)] += 2.0 * self.zeta / self.omega;
        out.k[(iv, ix)] += 1.0;
    }
}

/// A stand-alone spool (for valves built from separate orifices, e.g. an
/// [`super::orifice::Orifice`] with [`super::orifice::Opening::Spool`]).
#[derive(Clone, Debug)]
pub struct Spool {
    name: String,
    ids: [UnknownId; 2],
    signal: SignalId,
    response: SpoolResponse,
}

impl Spool {
    /// Spool with position `x` and velocity `v` unknowns driven by `signal`.
    pub fn new(
        name: impl Into<String>,
        x: UnknownId,
        v: UnknownId,
        signal: SignalId,
        response: SpoolResponse,
    ) -> Result<Self, HydError> {
        let name = name.into();
        response.validate(&format!("spool {name}"))?;
        Ok(Self {
            name,
            ids: [x, v],
            signal,
            response,
        })
    }
}

impl Element for Spool {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let cmd = self.response.command(ctx, self.signal);
        self.response.add_rows(cmd, 0, 1, s, out);
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("position", "1")]
    }
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        out[0] = s.u[0];
    }
}
