//! Pressure relief valve with spool dynamics (seed 000 ch. 2.5.5, eq. 104-113).
//!
//! Spool (eq. 109-110): `m x'' + c x' + k x = p1 As1 - p2 As2 - F_flow`, with the
//! steady flow force `F_flow = 2 Cd A(x) (p1 - p2) cos(69 deg)` acting to close.
//! Opening (eq. 105-108): `x_st = p_open As1 / k`,
//! `A(x) = A_leak + A_max H((x - x_st) / x_full)`, `H(s) = 3 s^2 - 2 s^3` on
//! [0, 1] (the Hermite fit, zero slope at both ends). Flow `p1 -> p2` by the
//! Ellman-Piché law (eq. 89). The pump and the volumes of eq. 112 are separate
//! elements at the same nodes.
//!
//! Unknowns `[p1, p2, x, v]`; rows: node rows (flow), `dx/dt - v`,
//! `(m dv/dt + c v + k x - p1 As1 + p2 As2 + F_flow) / k` (spool force balance in m).

use crate::model::{
    Element, EnergyTerm, EvalContext, Field, LocalContribution, LocalState, Order, OutputSpec, UnknownId, Unknowns,
};

use super::error::{HydError, non_negative, positive};
use super::orifice::OrificeLaw;
use super::smooth::smoothstep;

/// Jet angle of a sharp-edged spool port (seed 000 after Fonselius et al.), rad.
pub const JET_ANGLE: f64 = 69.0 * std::f64::consts::PI / 180.0;

/// Parameters of a relief valve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReliefValveParams {
    /// Spool mass, kg.
    pub mass: f64,
    /// Viscous damping, N s/m.
    pub damping: f64,
    /// Spring rate, N/m.
    pub spring: f64,
    /// Inlet-side spool area, m^2.
    pub area_inlet: f64,
    /// Outlet-side spool area, m^2.
    pub area_outlet: f64,
    /// Cracking (opening) pressure, Pa.
    pub opening_pressure: f64,
    /// Spool travel from cracking to full opening, m.
    pub full_stroke: f64,
    /// Full opening area, m^2.
    pub max_area: f64,
    /// Leakage area when closed, m^2.
    pub leakage: f64,
    /// Flow law of the port.
    pub law: OrificeLaw,
}

impl ReliefValveParams {
    /// Spool position where the port starts to open, m (eq. 108).
    pub fn crack_position(&self) -> f64 {
        self.opening_pressure * self.area_inlet / self.spring
    }

    /// Port area and `dA/dx`.
    pub fn area(&self, x: f64) -> (f64, f64) {
        let (h, dh) = smoothstep((x - self.crack_position()) / self.full_stroke);
        (self.leakage + self.max_area * h, self.max_area * dh / self.full_stroke)
    }

    /// Steady inlet pressure (outlet at 0 gauge) that passes flow `q`:
    /// the spool balance `k x = p1 (As1 - 2 Cd A(x) cos 69)` and the orifice
    /// law `q = Cd A(x) sqrt(2 p1 / rho)`, solved by bisection on the opening.
    /// This is the setting plus the override at that flow.
    pub fn steady_inlet_pressure(&self, q: f64) -> f64 {
        let cos = JET_ANGLE.cos();
        let p_of = |xi: f64| {
            let x = self.crack_position() + xi * self.full_stroke;
            let a = self.area(x).0;
            (self.spring * x / (self.area_inlet - 2.0 * self.law.cd * a * cos), a)
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let (p, a) = p_of(mid);
            if self.law.flow(p, a).0 < q {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        p_of(0.5 * (lo + hi)).0
    }

    /// The cracking pressure that makes the steady inlet pressure at flow `q`
    /// equal `p_full` (the other parameters fixed): the valve "set so that the
    /// whole pump flow passes at 150 bar" of seed 000 ch. 3.4.3.
    pub fn opening_pressure_for(&self, p_full: f64, q: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, p_full);
        let mut trial = *self;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            trial.opening_pressure = mid;
            if trial.steady_inlet_pressure(q) < p_full {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// A pressure relief valve from `p1` (inlet) to `p2` (outlet).
#[derive(Clone, Debug)]
pub struct ReliefValve {
    name: String,
    ids: [UnknownId; 4],
    p: ReliefValveParams,
}

impl ReliefValve {
    /// Adds the spool lift `{name}.spool_x` (scale 1 mm) and its rate
    /// `{name}.spool_v` (scale 0.1 m/s), both first order, field Spool.
    pub fn add_spool_unknowns(unknowns: &mut Unknowns, name: &str) -> [UnknownId; 2] {
        [
            unknowns.add(format!("{name}.spool_x"), Order::First, Field::Spool, 1e-3),
            unknowns.add(format!("{name}.spool_v"), Order::First, Field::Spool, 1e-1),
        ]
    }

    /// The spool lift and rate unknowns.
    pub fn spool_unknowns(&self) -> [UnknownId; 2] {
        [self.ids[2], self.ids[3]]
    }

    /// A relief valve with spool unknowns `x`, `v`.
    pub fn new(
        name: impl Into<String>,
        p1: UnknownId,
        p2: UnknownId,
        x: UnknownId,
        v: UnknownId,
        p: ReliefValveParams,
    ) -> Result<Self, HydError> {
        let name = name.into();
        let c = format!("relief valve {name}");
        positive(&c, "mass", p.mass)?;
        non_negative(&c, "damping", p.damping)?;
        positive(&c, "spring", p.spring)?;
        positive(&c, "area_inlet", p.area_inlet)?;
        non_negative(&c, "area_outlet", p.area_outlet)?;
        non_negative(&c, "opening_pressure", p.opening_pressure)?;
        positive(&c, "full_stroke", p.full_stroke)?;
        positive(&c, "max_area", p.max_area)?;
        non_negative(&c, "leakage", p.leakage)?;
        Ok(Self {
            name,
            ids: [p1, p2, x, v],
            p,
        })
    }

    /// Parameters.
    pub fn params(&self) -> &ReliefValveParams {
        &self.p
    }
}

impl Element for ReliefValve {
    fn name(&self) -> &str {
        &self.name
    }
    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }
    fn evaluate(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let p = &self.p;
        let (p1, p2, x, v) = (s.u[0], s.u[1], s.u[2], s.u[3]);
        let dp = p1 - p2;
        let (a, da) = p.area(x);
        let (q, dq, dqa) = p.law.flow(dp, a);
        out.residual[0] += q;
        out.residual[1] -= q;
        out.k[(0, 0)] += dq;
        out.k[(0, 1)] -= dq;
        out.k[(1, 0)] -= dq;
        out.k[(1, 1)] += dq;
        out.k[(0, 2)] += dqa * da;
        out.k[(1, 2)] -= dqa * da;
        // spool
        out.residual[2] += s.v[2] - v;
        out.c[(2, 2)] += 1.0;
        out.k[(2, 3)] -= 1.0;
        let g = 2.0 * p.law.cd * JET_ANGLE.cos();
        let f_flow = g * a * dp;
        let kinv = 1.0 / p.spring;
        out.residual[3] +=
            kinv * (p.mass * s.v[3] + p.damping * v + p.spring * x - p1 * p.area_inlet + p2 * p.area_outlet + f_flow);
        out.c[(3, 3)] += kinv * p.mass;
        out.k[(3, 3)] += kinv * p.damping;
        out.k[(3, 2)] += kinv * (p.spring + g * da * dp);
        out.k[(3, 0)] += kinv * (-p.area_inlet + g * a);
        out.k[(3, 1)] += kinv * (p.area_outlet - g * a);
    }
    fn evaluate_residual(&self, _ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let p = &self.p;
        let (p1, p2, x, v) = (s.u[0], s.u[1], s.u[2], s.u[3]);
        let dp = p1 - p2;
        let (a, _) = p.area(x);
        let q = p.law.flow(dp, a).0;
        out.residual[0] += q;
        out.residual[1] -= q;
        out.residual[2] += s.v[2] - v;
        let g = 2.0 * p.law.cd * JET_ANGLE.cos();
        let f_flow = g * a * dp;
        let kinv = 1.0 / p.spring;
        out.residual[3] +=
            kinv * (p.mass * s.v[3] + p.damping * v + p.spring * x - p1 * p.area_inlet + p2 * p.area_outlet + f_flow);
    }
    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![
            OutputSpec::new("flow", "m3/s"),
            OutputSpec::new("spool", "m"),
            EnergyTerm::PowerLoss.spec(),
        ]
    }
    /// Flow, spool position, and the power dissipated `(p1 - p2) Q`.
    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let (a, _) = self.p.area(s.u[2]);
        let q = self.p.law.flow(s.u[0] - s.u[1], a).0;
        out[0] = q;
        out[1] = s.u[2];
        out[2] = (s.u[0] - s.u[1]) * q;
    }
}
