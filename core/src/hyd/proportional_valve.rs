//! Proportional 4/3 valve driven by a joystick or controller command
//! (seed 003 "valve dynamics, relative opening, flow paths"): command
//! saturation, transport delay (exact signal shift, or a Padé approximant
//! whose states belong to the model), second-order spool response and the
//! flow paths of a [`DirectionalValve`] (geometric edges or tabled relative
//! openings). The spool's overshoot past its end positions has no effect on
//! the flows: the openings hold their end values outside the spool travel
//! (seed 003: "saturation is needed ... because of possible overshoot").
//!
//! Valve data sheets give a nominal flow `Q_N` per path at a nominal
//! pressure drop `dp_N`; [`nominal_area`] turns it into the full-open area
//! of the turbulent law, `A = Q_N / (Cd sqrt(2 dp_N / rho))`.
//!
//! Unknowns `[p_P, p_T, p_A, p_B, x, v]` followed by the delay states.

use crate::model::{
    Element, EvalContext, Field, LocalContribution, LocalState, Order, OutputSpec, SignalId, UnknownId, Unknowns,
};

use super::directional_valve::{DirectionalValve, DirectionalValveParams};
use super::error::{HydError, positive};
use super::orifice::OrificeLaw;
use super::pade_delay::PadeDelay;

/// How the command delay is modelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandDelay {
    /// The command signal read at `t - tau` (exact).
    Shift,
    /// Padé approximant of order 1 or 2 (one or two state unknowns).
    Pade(usize),
}

/// Full-open area (m^2) that passes `q_nominal` (m^3/s) at `dp_nominal` (Pa)
/// on the turbulent branch of `law`.
pub fn nominal_area(component: &str, law: &OrificeLaw, q_nominal: f64, dp_nominal: f64) -> Result<f64, HydError> {
    positive(component, "nominal_flow", q_nominal)?;
    positive(component, "nominal_pressure_drop", dp_nominal)?;
    if dp_nominal <= law.transition_pressure() {
        return Err(HydError::InvalidParameter {
            component: component.into(),
            field: "nominal_pressure_drop",
            value: dp_nominal,
            reason: "must lie above the laminar transition pressure of the path",
        });
    }
    Ok(q_nominal / (law.cd * (2.0 * dp_nominal / law.density).sqrt()))
}

/// A proportional valve element.
#[derive(Clone, Debug)]
pub struct ProportionalValve {
    name: String,
    ids: Vec<UnknownId>,
    signal: SignalId,
    valve: DirectionalValve,
    pade: Option<PadeDelay>,
}

const X: usize = 4;
const V: usize = 5;
const FIRST_DELAY_STATE: usize = 6;

impl ProportionalValve {
    /// Most Padé delay states a valve takes (order 2).
    pub const MAX_DELAY_STATES: usize = 2;

    /// Adds the `order` (at most [`Self::MAX_DELAY_STATES`]) Padé delay
    /// states `{name}.delay_k` (first order, field Spool, scale 0.1 of the
    /// relative command).
    pub fn add_delay_unknowns(unknowns: &mut Unknowns, name: &str, order: usize) -> Vec<UnknownId> {
        (0..order.min(Self::MAX_DELAY_STATES))
            .map(|k| unknowns.add(format!("{name}.delay_{k}"), Order::First, Field::Spool, 0.1))
            .collect()
    }

    /// A valve between ports `[p_P, p_T, p_A, p_B]` with spool unknowns
    /// `[x, v]` and, for a Padé delay, its `order` state unknowns
    /// `delay_states`, driven by the relative command `signal`. The delay
    /// time is `params.spool.delay`.
    pub fn new(
        name: impl Into<String>,
        ports: [UnknownId; 4],
        spool: [UnknownId; 2],
        delay_states: &[UnknownId],
        signal: SignalId,
        params: DirectionalValveParams,
        delay: CommandDelay,
    ) -> Result<Self, HydError> {
        let name = name.into();
        let c = format!("proportional valve {name}");
        let pade = match delay {
            CommandDelay::Shift => None,
            CommandDelay::Pade(order) => Some(PadeDelay::new(&c, order, params.spool.delay)?),
        };
        let states = pade.map_or(0, |p| p.states());
        if delay_states.len() != states {
            return Err(HydError::InvalidParameter {
                component: c,
                field: "delay_states",
                value: delay_states.len() as f64,
                reason: "needs one unknown per Padé order (none for a shifted command)",
            });
        }
        let valve = DirectionalValve::new(name.clone(), ports, spool, signal, params)?;
        let mut ids = valve.unknowns().to_vec();
        ids.extend_from_slice(delay_states);
        Ok(Self {
            name,
            ids,
            signal,
            valve,
            pade,
        })
    }

    /// The command reaching the spool: saturated and delayed, with its
    /// derivatives by the delay states.
    fn spool_command(&self, ctx: &EvalContext, s: &LocalState) -> (f64, [f64; 2]) {
        let spool = &self.valve.params().spool;
        match &self.pade {
            None => (spool.command(ctx, self.signal), [0.0; 2]),
            Some(p) => {
                let u = ctx.signals.value(self.signal, ctx.t).clamp(spool.min, spool.max);
                p.output(u, FIRST_DELAY_STATE, s)
            }
        }
    }
}

impl Element for ProportionalValve {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        self.valve.add_flow_rows(s, out);
        let spool = &self.valve.params().spool;
        let (cmd, dcmd) = self.spool_command(ctx, s);
        spool.add_rows(cmd, X, V, s, out);
        if let Some(p) = &self.pade {
            let u = ctx.signals.value(self.signal, ctx.t).clamp(spool.min, spool.max);
            p.add_rows(u, FIRST_DELAY_STATE, s, out);
            for k in 0..p.states() {
                out.k[(V, FIRST_DELAY_STATE + k)] -= dcmd[k];
            }
        }
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        let mut specs = self.valve.output_specs();
        specs.push(OutputSpec::new("command", "1"));
        specs
    }

    fn outputs(&self, ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        let n = out.len() - 1;
        self.valve.outputs(ctx, s, &mut out[..n]);
        out[n] = self.spool_command(ctx, s).0;
    }
}
