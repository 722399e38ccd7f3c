//! Load holding (counterbalance) valve, seed 001 ch. 4.3.1: a check valve
//! for free flow from the valve side (p2) to the load (p1), and a
//! pilot-assisted relief from the load to the valve side. The relief opens
//! when the pilot pressure reaches `p_x = (p_o + p_2 - p_1) / r_p` (eq. 4.1),
//! i.e. when the opening measure `m = p1 - p2 + r_p p_x - p_o` turns positive:
//! `A_relief = A_leak + A_max r(m / dp_open)` with the C1 rounded ramp `r`.
//! The pilot line draws no flow. Unknowns `[p1 (load), p2 (valve side), p_x (pilot)]`.

use crate::model::{Element, EnergyTerm, EvalContext, LocalContribution, LocalState, OutputSpec, UnknownId};

use super::check_valve::CheckValveParams;
use super::error::{HydError, non_negative, positive};
use super::orifice::OrificeLaw;
use super::smooth::rounded_ramp;

/// Parameters of the pilot-assisted relief part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PilotReliefParams {
    /// Pressure setting `p_o`, Pa.
    pub setting: f64,
    /// Pilot ratio `r_p`.
    pub pilot_ratio: f64,
    /// Opening measure over which the relief opens fully, Pa.
    pub open_band: f64,
    /// Full opening area, m^2.
    pub max_area: f64,
    /// Leakage area, m^2.
    pub leakage: f64,
    /// Flow law.
    pub law: OrificeLaw,
}

/// A load holding valve.
#[derive(Clone, Debug)]
pub struct LoadHoldingValve {
    name: String,
    ids: [UnknownId; 3],
    check: CheckValveParams,
    relief: PilotReliefParams,
}

impl LoadHoldingValve {
    /// Valve between load `p1`, valve side `p2` and pilot `px`.
    pub fn new(
        name: impl Into<String>,
        p1: UnknownId,
        p2: UnknownId,
        px: UnknownId,
        check: CheckValveParams,
        relief: PilotReliefParams,
    ) -> Result<Self, HydError> {
        let name = name.into();
        let c = format!("load holding valve {name}");
        check.validate(&c)?;
        positive(&c, "relief.setting", relief.setting)?;
        positive(&c, "relief.pilot_ratio", relief.pilot_ratio)?;
        positive(&c, "relief.open_band", relief.open_band)?;
        positive(&c, "relief.max_area", relief.max_area)?;
        non_negative(&c, "relief.leakage", relief.leakage)?;
        Ok(Self {
            name,
            ids: [p1, p2, px],
            check,
            relief,
        })
    }

    /// Pilot pressure at which the relief starts to open (eq. 4.1).
    pub fn opening_pilot_pressure(&self, p1: f64, p2: f64) -> f64 {
        (self.relief.setting + p2 - p1) / self.relief.pilot_ratio
    }

    /// Net flow load -> valve side and its derivatives in `p1`, `p2`, `px`.
    fn flow(&self, s: &LocalState) -> (f64, [f64; 3]) {
        let (p1, p2, px) = (s.u[0], s.u[1], s.u[2]);
        let r = &self.relief;
        let m = p1 - p2 + r.pilot_ratio * px - r.setting;
        let (y, dy) = rounded_ramp(m / r.open_band, 0.5);
        let a = r.leakage + r.max_area * y;
        let (qr, dqr, dqa) = r.law.flow(p1 - p2, a);
        let da = r.max_area * dy / r.open_band; // dA/dm
        let (qc, dqc) = self.check.flow(p2 - p1);
        let q = qr - qc;
        let d1 = dqr + dqa * da + dqc;
        let d2 = -dqr - dqa * da - dqc;
        let dx = dqa * da * r.pilot_ratio;
        (q, [d1, d2, dx])
    }
}

impl Element for LoadHoldingValve {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let (q, d) = self.flow(s);
        out.residual[0] += q;
        out.residual[1] -= q;
        for j in 0..3 {
            out.k[(0, j)] += d[j];
            out.k[(1, j)] -= d[j];
        }
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("flow", "m3/s"), EnergyTerm::PowerLoss.spec()]
    }
    /// Net flow load -> valve side, and the power dissipated `(p1 - p2) Q`
    /// (the pilot port takes no flow).
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let q = self.flow(s).0;
        out[0] = q;
        out[1] = (s.u[0] - s.u[1]) * q;
    }
}
