//! Gas-loaded accumulator (seed 002 eq. 6.5-6.6): polytropic gas
//! `p_abs V_g^n = p0_abs V0^n`, `V_g = V0 - V_f`, with the fluid volume `V_f`
//! as a state. The gas pressure equals the node pressure, so the fluid
//! volume follows `V_f = V0 (1 - (p0_abs / p_abs)^(1/n))` (eq. 6.6); its time
//! derivative is eq. 6.5, `dV_f/dt = V_g / (n p_abs) dp/dt`, and the flow
//! into the accumulator `dV_f/dt` leaves the node. Below the precharge the
//! accumulator is empty: `p_abs` enters through a C1 soft maximum with the
//! precharge of width 2 % of the precharge.
//!
//! Unknowns `[p (node), V_f]`; rows: node row `+ dV_f/dt`; state row
//! `dV_f/dt - V_eq'(p) dp/dt + (V_f - V_eq(p)) / tau` (eq. 6.5 with the
//! gas law eq. 6.6 enforced by a relaxation of time constant
//! `tau` = 1 ms, so a start off the gas law or an integration error decays
//! instead of drifting; the row keeps its own rate, as a first-order state needs).

use crate::model::{
    Element, EnergyTerm, EvalContext, Field, LocalContribution, LocalState, Order, OutputSpec, UnknownId, Unknowns,
};

use super::error::{HydError, non_negative, positive};
use super::fluid::P_ATM;
use super::smooth::soft_max;

/// Relaxation time of the gas-law constraint, s.
pub const RELAXATION_TIME: f64 = 1e-3;

/// A gas accumulator on one node.
#[derive(Clone, Debug)]
pub struct Accumulator {
    name: String,
    ids: [UnknownId; 2],
    volume: f64,
    precharge_abs: f64,
    exponent: f64,
}

impl Accumulator {
    /// Adds the fluid volume `{name}.fluid_volume` (first order, field
    /// Internal), scaled to a tenth of the shell volume `volume` (m^3, at
    /// least 1e-9).
    pub fn add_fluid_volume_unknown(unknowns: &mut Unknowns, name: &str, volume: f64) -> UnknownId {
        unknowns.add(
            format!("{name}.fluid_volume"),
            Order::First,
            Field::Internal,
            0.1 * volume.max(1e-9),
        )
    }

    /// The fluid volume unknown.
    pub fn fluid_volume_unknown(&self) -> UnknownId {
        self.ids[1]
    }

    /// Shell gas volume `volume` (m^3), precharge (gauge, Pa), polytropic
    /// exponent `exponent` (1 isothermal .. 1.4 adiabatic).
    pub fn new(
        name: impl Into<String>,
        node: UnknownId,
        fluid_volume: UnknownId,
        volume: f64,
        precharge: f64,
        exponent: f64,
    ) -> Result<Self, HydError> {
        let name = name.into();
        let c = format!("accumulator {name}");
        positive(&c, "volume", volume)?;
        non_negative(&c, "precharge", precharge)?;
        positive(&c, "exponent", exponent)?;
        Ok(Self {
            name,
            ids: [node, fluid_volume],
            volume,
            precharge_abs: precharge + P_ATM,
            exponent,
        })
    }

    /// Equilibrium fluid volume at gauge pressure `p` and its derivative (eq. 6.6).
    pub fn fluid_volume(&self, p: f64) -> (f64, f64) {
        let (pe, dpe) = soft_max(p + P_ATM, self.precharge_abs, 0.02 * self.precharge_abs);
        let r = (self.precharge_abs / pe).powf(1.0 / self.exponent);
        (self.volume * (1.0 - r), self.volume * r / (self.exponent * pe) * dpe)
    }

    /// `V_eq(p)`, `V_eq'(p)` and `V_eq''(p)`.
    fn fluid_volume_curvature(&self, p: f64) -> (f64, f64, f64) {
        let d = 0.02 * self.precharge_abs;
        let (pe, s1) = soft_max(p + P_ATM, self.precharge_abs, d);
        let y = p + P_ATM - self.precharge_abs;
        let r = (y * y + d * d).sqrt();
        let s2 = 0.5 * d * d / (r * r * r);
        let n = self.exponent;
        let q = (self.precharge_abs / pe).powf(1.0 / n);
        let v1 = self.volume * q / (n * pe);
        let v2 = -self.volume * q * (1.0 + 1.0 / n) / (n * pe * pe);
        (self.volume * (1.0 - q), v1 * s1, v2 * s1 * s1 + v1 * s2)
    }

    /// Gas pressure (gauge) for fluid volume `vf` from the gas law.
    pub fn gas_pressure(&self, vf: f64) -> f64 {
        let vg = (self.volume - vf).max(1e-12 * self.volume);
        self.precharge_abs * (self.volume / vg).powf(self.exponent) - P_ATM
    }
}

impl Element for Accumulator {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        // node loses dV_f/dt
        out.residual[0] += s.v[1];
        out.c[(0, 1)] += 1.0;
        let (veq, dveq, d2veq) = self.fluid_volume_curvature(s.u[0]);
        let lambda = 1.0 / RELAXATION_TIME;
        let dp = s.v[0];
        out.residual[1] += s.v[1] - dveq * dp + lambda * (s.u[1] - veq);
        out.c[(1, 1)] += 1.0;
        out.c[(1, 0)] -= dveq;
        out.k[(1, 1)] += lambda;
        out.k[(1, 0)] -= d2veq * dp + lambda * dveq;
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![
            OutputSpec::new("fluid_volume", "m3"),
            OutputSpec::new("gas_pressure", "Pa"),
            EnergyTerm::CompressionPower.spec_of("gas"),
        ]
    }
    /// Fluid volume, gas pressure, and the power stored in the gas,
    /// `p dV_f/dt` (the polytropic gas is lossless).
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        out[0] = s.u[1];
        out[1] = self.gas_pressure(s.u[1]);
        out[2] = s.u[0] * s.v[1];
    }
}
